#pragma once
// Running another program to its end: the plots of `disnode plot` and `disnode sweep` (python3)
// and the live runs of sweep (`disnode run`). No shell: the arguments are passed as they are.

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

// The Python the program's plots and reports run on: $DISNODE_PYTHON, else /usr/bin/python3
// (Debian's, with python3-matplotlib).
std::filesystem::path python();

// Runs a Python script the program carries (node/embedded_text.hpp.in) as `python -I - args`,
// the script on standard input, isolated from the working folder, the PYTHON* variables and the
// user's site packages; returns its exit status as run_child does.
int run_python(std::string_view script, const std::vector<std::string>& args);

// The exit status of a script the program carries when matplotlib cannot be imported.
inline constexpr int kNoMatplotlib = 3;

// Runs a script the program carries with run_python and throws RunError unless it exits 0,
// saying what failed: matplotlib missing (status kNoMatplotlib: how to install it), Python that
// could not start, or the script's own failure (its message went to stderr before). `what`
// names the script in the message ("the plotter").
void run_python_script(std::string_view what, std::string_view script,
                       const std::vector<std::string>& args);

}  // namespace disnode::node
