#pragma once
// Running another program: fed while it runs (ffmpeg, the frames of `run --video`), or to its
// end (the plots of `disnode plot` and `disnode sweep` in python3, the live runs of sweep). No
// shell: the arguments are passed as they are.

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace disnode::node {

// The first executable file called program in the directories of $PATH, if any.
std::optional<std::filesystem::path> find_on_path(std::string_view program);

// A program started with its standard input a pipe from this process.
class ChildProcess {
 public:
  // Starts program (a path) with args (argv[1...]), its stdout and stderr into `output` when
  // given (else this process's). Throws RunError when it cannot start.
  ChildProcess(const std::filesystem::path& program, const std::vector<std::string>& args,
               const std::optional<std::filesystem::path>& output = std::nullopt);
  // finish() if it was not called, its status dropped.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  // Writes all of data to the child's standard input; false (errno saying why) when it no longer
  // reads, or after finish(). The calling thread gets no SIGPIPE.
  bool write(std::string_view data);

  // Closes its standard input and waits for it to end: after timeout_s (when > 0) it is sent
  // SIGTERM, and SIGKILL 2 s later. Returns its exit status, -1 when a signal ended it.
  int finish(double timeout_s = 0);

 private:
  pid_t child_ = -1;
  int stdin_ = -1;
  std::optional<int> status_;
};

struct ChildOptions {
  std::string_view input;                       // written to the child's stdin, then closed
  std::optional<std::filesystem::path> output;  // stdout and stderr go here (else inherited)
  double timeout_s = 0;                         // > 0: SIGTERM after this, SIGKILL 2 s later
};

// Runs program (a path) with args (argv[1...]), `options.input` its standard input, and waits
// for it; returns its exit status, or -1 when it could not start or ended by a signal.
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
