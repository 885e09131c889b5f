#include "node/io/child_process.hpp"

#include <cstdlib>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <string>
#include <system_error>
#include <thread>

#include "dynamics/error.hpp"

extern char** environ;

namespace disnode::node {

namespace {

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

std::optional<std::filesystem::path> find_on_path(std::string_view program) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  std::string_view dirs(path);
  while (true) {
    const std::size_t colon = dirs.find(':');
    const std::string_view dir = dirs.substr(0, colon);
    const std::filesystem::path candidate =
        std::filesystem::path(dir.empty() ? "." : std::string(dir)) / std::string(program);
    std::error_code ec;
    if (std::filesystem::is_regular_file(candidate, ec) && ::access(candidate.c_str(), X_OK) == 0) {
      return candidate;
    }
    if (colon == std::string_view::npos) return std::nullopt;
    dirs.remove_prefix(colon + 1);
  }
}

ChildProcess::ChildProcess(const std::filesystem::path& program,
                           const std::vector<std::string>& args,
                           const std::optional<std::filesystem::path>& output) {
  std::vector<std::string> argv_text{program.string()};
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);

  // the child reads the pipe as stdin; this end is close-on-exec
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw RunError("cannot start " + program.string() + ": pipe: " + std::strerror(errno));
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
  if (output) {
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output->c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  }
  const int spawned =
      posix_spawn(&child_, program.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (spawned != 0) {
    ::close(fds[1]);
    throw RunError("cannot start " + program.string() + ": " + std::strerror(spawned));
  }
  stdin_ = fds[1];
}

ChildProcess::~ChildProcess() {
  finish();
}

bool ChildProcess::write(std::string_view data) {
  if (stdin_ < 0) return false;
  // SIGPIPE held back on this thread, so that a child gone is a failed write, not a signal
  sigset_t pipe_only, previous;
  sigemptyset(&pipe_only);
  sigaddset(&pipe_only, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_only, &previous);
  bool ok = true;
  while (!data.empty()) {
    const ssize_t n = ::write(stdin_, data.data(), data.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ok = false;
      break;
    }
    data.remove_prefix(static_cast<std::size_t>(n));
  }
  // the SIGPIPE this thread may have raised is taken before unblocking; errno says why it failed
  const int failure = errno;
  if (!ok && failure == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_only, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  errno = failure;
  return ok;
}

int ChildProcess::finish(double timeout_s) {
  if (status_) return *status_;
  if (stdin_ >= 0) ::close(stdin_);
  stdin_ = -1;
  status_ = wait_for(child_, timeout_s);
  return *status_;
}

int run_child(const std::filesystem::path& program, const std::vector<std::string>& args,
              const ChildOptions& options) {
  try {
    ChildProcess child(program, args, options.output);
    child.write(options.input);
    return child.finish(options.timeout_s);
  } catch (const RunError&) {
    return -1;  // it could not start
  }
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
