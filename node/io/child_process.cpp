#include "node/io/child_process.hpp"

#include <cstdlib>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <string>
#include <thread>

#include "dynamics/error.hpp"

extern char** environ;

namespace disnode::node {

namespace {

// writes everything unless the reader goes away
void write_all(int fd, std::string_view data) {
  while (!data.empty()) {
    const ssize_t n = ::write(fd, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    data.remove_prefix(static_cast<std::size_t>(n));
  }
}

// waits for the child, signalling it once the timeout has passed
int wait_for(pid_t child, double timeout_s) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  bool terminated = false;
  for (;;) {
    int status = 0;
    const pid_t waited = ::waitpid(child, &status, timeout_s > 0 ? WNOHANG : 0);
    if (waited == child) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    if (waited < 0 && errno != EINTR) return -1;
    if (timeout_s <= 0) continue;
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - start).count();
    if (!terminated && elapsed_s > timeout_s) {
      ::kill(child, SIGTERM);
      terminated = true;
    } else if (elapsed_s > timeout_s + 2.0) {
      ::kill(child, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

}  // namespace

int run_child(const std::filesystem::path& program, const std::vector<std::string>& args,
              const ChildOptions& options) {
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  // stdin from a pipe; stdout and stderr to the output file
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return -1;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  if (options.output) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, options.output->c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  pid_t child = -1;
  const int spawned = posix_spawn(&child, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    return -1;
  }

  // a child that stops reading must not kill us with SIGPIPE
  struct sigaction ignore {};
  struct sigaction previous {};
  ignore.sa_handler = SIG_IGN;
  ::sigaction(SIGPIPE, &ignore, &previous);
  write_all(fds[1], options.input);
  ::close(fds[1]);
  ::sigaction(SIGPIPE, &previous, nullptr);
  return wait_for(child, options.timeout_s);
}

std::filesystem::path python() {
  const char* chosen = std::getenv("DISNODE_PYTHON");
  return chosen != nullptr && *chosen != '\0' ? chosen : "/usr/bin/python3";
}

int run_python(std::string_view script, const std::vector<std::string>& args) {
  // isolated (-I): no working folder or script folder on sys.path, no PYTHON* variables, no
  // user site packages, so that a matplotlib.py where the user stands is not what runs
  std::vector<std::string> argv{"-I", "-"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildOptions options;
  options.input = script;
  return run_child(python(), argv, options);
}

void run_python_script(std::string_view what, std::string_view script,
                       const std::vector<std::string>& args) {
  const int status = run_python(script, args);
  const std::string name(what);
  if (status == 0) return;
  if (status == kNoMatplotlib) {
    throw RunError(name + " needs matplotlib for " + python().string() +
                   ": apt-get install python3-matplotlib (scripts/setup installs it)");
  }
  if (status < 0) {
    throw RunError(name + " did not run: " + python().string() +
                   " could not start or was killed (DISNODE_PYTHON chooses the Python)");
  }
  throw RunError(name + " failed: " + python().string() + " exited with status " +
                 std::to_string(status) + " (its message is above)");
}

}  // namespace disnode::node
