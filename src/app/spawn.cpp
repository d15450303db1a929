#include "app/spawn.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>

namespace meihua::app {
namespace {

// What the signal handler needs while a child runs (set before it is installed).
std::atomic<pid_t> g_child{0};
char g_remove[4096] = {0};

void forward_and_die(int sig) {
  // Only async-signal-safe calls: kill, unlink, sigaction, raise.
  if (const pid_t child = g_child.load(); child > 0) ::kill(child, sig == SIGHUP ? SIGTERM : sig);
  if (g_remove[0]) ::unlink(g_remove);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  ::sigaction(sig, &dfl, nullptr);
  ::raise(sig);
}

constexpr int kForwarded[] = {SIGINT, SIGTERM, SIGHUP};

// Installs forward_and_die for the signals above for as long as it lives, and puts back
// what was there (the default: die) after.
class SignalForwarding {
 public:
  SignalForwarding() {
    struct sigaction sa {};
    sa.sa_handler = forward_and_die;
    sigemptyset(&sa.sa_mask);
    for (size_t i = 0; i < std::size(kForwarded); ++i) ::sigaction(kForwarded[i], &sa, &old_[i]);
  }
  ~SignalForwarding() {
    for (size_t i = 0; i < std::size(kForwarded); ++i) ::sigaction(kForwarded[i], &old_[i], nullptr);
  }

 private:
  struct sigaction old_[std::size(kForwarded)] {};
};

}  // namespace

std::string program_path(const std::string& name) {
  if (name.empty()) return {};
  auto executable = [](const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return executable(name) ? name : std::string();
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + name;
    if (executable(candidate)) return candidate;
    start = colon + 1;
  }
  return {};
}

bool find_program(const std::string& name) { return !program_path(name).empty(); }

int run_program(const std::vector<std::string>& argv, std::string* error, const std::string& remove_on_signal,
                std::string* first_error_line) {
  if (argv.empty()) {
    if (error) *error = "no program to run";
    return -1;
  }
  const std::string exe = program_path(argv[0]);
  if (exe.empty()) {
    if (error) *error = "cannot start " + argv[0] + ": not found in $PATH";
    return -1;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  // The child reports a failed exec through this pipe (closed by a successful exec).
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(errno);
    return -1;
  }
  int err_pipe[2] = {-1, -1};
  if (first_error_line && ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    const int e = errno;
    ::close(report[0]);
    ::close(report[1]);
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(e);
    return -1;
  }
  if (remove_on_signal.size() < sizeof g_remove) {
    std::memcpy(g_remove, remove_on_signal.c_str(), remove_on_signal.size() + 1);
  }
  SignalForwarding forwarding;
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // In the child, until exec: async-signal-safe calls only.
    struct sigaction dfl {};
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    for (const int sig : kForwarded) ::sigaction(sig, &dfl, nullptr);
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // meihua died before the line above
    if (err_pipe[1] >= 0) ::dup2(err_pipe[1], STDERR_FILENO);  // (dup2 clears close-on-exec)
    ::execv(exe.c_str(), args.data());
    const int e = errno;
    (void)!::write(report[1], &e, sizeof e);
    ::_exit(127);
  }
  ::close(report[1]);
  if (err_pipe[1] >= 0) ::close(err_pipe[1]);
  if (pid < 0) {
    if (err_pipe[0] >= 0) ::close(err_pipe[0]);
    const int e = errno;
    ::close(report[0]);
    g_remove[0] = 0;
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(e);
    return -1;
  }
  g_child.store(pid);
  int exec_errno = 0;
  ssize_t n;
  while ((n = ::read(report[0], &exec_errno, sizeof exec_errno)) < 0 && errno == EINTR) {
  }
  ::close(report[0]);
  if (err_pipe[0] >= 0) {
    // Read to the end (the child's exit closes it), keeping the first line.
    std::string head;
    bool have_line = false;
    char buf[4096];
    for (;;) {
      const ssize_t got = ::read(err_pipe[0], buf, sizeof buf);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      for (ssize_t i = 0; i < got && !have_line; ++i) {
        const char c = buf[i];
        if (c == '\n' || c == '\r') {
          have_line = !head.empty();
        } else if (head.size() < 300) {
          head.push_back(c);
        }
      }
    }
    ::close(err_pipe[0]);
    *first_error_line = head;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) {
      g_child.store(0);
      g_remove[0] = 0;
      if (error) *error = "cannot wait for " + argv[0] + ": " + std::strerror(errno);
      return -1;
    }
  }
  g_child.store(0);
  g_remove[0] = 0;
  if (n == static_cast<ssize_t>(sizeof exec_errno)) {
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(exec_errno);
    return -1;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}


namespace {

// Waits for `pid` and returns its exit status (128 + signal when a signal ended it), and
// what it used into *usage when given.
int wait_status(pid_t pid, const std::string& name, std::string* error, ProgramUsage* usage = nullptr) {
  int status = 0;
  struct rusage ru {};
  while (::wait4(pid, &status, 0, &ru) < 0) {
    if (errno != EINTR) {
      if (error) *error = "cannot wait for " + name + ": " + std::strerror(errno);
      return -1;
    }
  }
  if (usage) {
    usage->cpu_seconds = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
                         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
    usage->peak_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // Linux: kilobytes
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

}  // namespace

int run_program_capture(const std::vector<std::string>& argv, std::string* out, std::string* err, std::string* error,
                        size_t max_bytes) {
  if (argv.empty()) {
    if (error) *error = "no program to run";
    return -1;
  }
  int out_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1};
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0) {
    if (error) *error = std::string("cannot create a pipe: ") + std::strerror(errno);
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
      if (fd >= 0) ::close(fd);
    }
    return -1;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  // Both pipes drained together: a program filling one while we block on the other
  // would otherwise wait forever.
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  std::string* sinks[2] = {out, err};
  int open_fds = 2;
  char buf[4096];
  while (open_fds > 0) {
    if (::poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        if (sinks[i] && sinks[i]->size() < max_bytes) {
          sinks[i]->append(buf, std::min(static_cast<size_t>(n), max_bytes - sinks[i]->size()));
        }
      } else if (n == 0 || errno != EINTR) {
        ::close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (const pollfd& p : fds) {
    if (p.fd >= 0) ::close(p.fd);
  }
  return wait_status(pid, argv[0], error);
}

namespace {

// fork + execv for a measured run: posix_spawn shares this process's memory until the
// exec, and Linux then counts this process's peak memory as the child's. A forked copy
// starts from this process's present memory instead.
pid_t fork_exec(const std::vector<char*>& args, bool quiet) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  // The child: only async-signal-safe calls until the exec.
  if (quiet) {
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) ::dup2(null, 1);
  }
  ::execv(args[0], args.data());
  ::_exit(127);
}

}  // namespace

int run_program(const std::vector<std::string>& argv, std::string* error, ProgramUsage* usage, bool quiet) {
  if (argv.empty()) {
    if (error) *error = "no program to run";
    return -1;
  }
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  int rc = 0;
  if (usage) {
    if (argv[0].find('/') == std::string::npos) {
      if (error) *error = "a measured run needs the program's path, got " + argv[0];
      return -1;
    }
    pid = fork_exec(args, quiet);
    rc = pid < 0 ? errno : 0;
  } else {
    posix_spawn_file_actions_t actions;
    ::posix_spawn_file_actions_init(&actions);
    if (quiet) ::posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    rc = ::posix_spawnp(&pid, args[0], &actions, nullptr, args.data(), environ);
    ::posix_spawn_file_actions_destroy(&actions);
  }
  if (rc != 0) {
    if (error) *error = "cannot start " + argv[0] + ": " + std::strerror(rc);
    return -1;
  }
  return wait_status(pid, argv[0], error, usage);
}

}  // namespace meihua::app
