#include "app/spawn.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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

}  // namespace meihua::app
