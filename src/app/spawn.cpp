#include "app/spawn.h"

#include <spawn.h>
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

extern char** environ;

namespace meihua::app {

bool find_program(const std::string& name) {
  if (name.empty()) return false;
  auto executable = [](const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(path.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) return executable(name);
  const char* path = std::getenv("PATH");
  const std::string dirs = path ? path : "/usr/local/bin:/usr/bin:/bin";
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t colon = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, colon - start);
    if (executable((dir.empty() ? std::string(".") : dir) + "/" + name)) return true;
    start = colon + 1;
  }
  return false;
}

int run_program(const std::vector<std::string>& argv, std::string* error) {
  return run_program(argv, error, nullptr, false);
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
  int status = 0;
  struct rusage ru {};
  while (::wait4(pid, &status, 0, &ru) < 0) {
    if (errno != EINTR) {
      if (error) *error = "cannot wait for " + argv[0] + ": " + std::strerror(errno);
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

}  // namespace meihua::app
