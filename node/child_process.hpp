#pragma once
// Running another program to its end: the plots of `disnode sweep` (python3) and its live runs
// (`disnode run`). No shell: the arguments are passed as they are.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace disnode::node {

struct ChildOptions {
  std::string_view input;                       // written to the child's stdin, then closed
  std::optional<std::filesystem::path> output;  // stdout and stderr go here (else inherited)
  double timeout_s = 0;                         // > 0: SIGTERM after this, SIGKILL 2 s later
};

// Runs program (a path) with args (argv[1...]) and waits for it; returns its exit status, or
// -1 when it could not start or ended by a signal.
int run_child(const std::filesystem::path& program, const std::vector<std::string>& args,
              const ChildOptions& options = {});

}  // namespace disnode::node
