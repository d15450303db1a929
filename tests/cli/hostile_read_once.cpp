// A command reads its performance file once: a second read could meet another file (or a
// FIFO swapped in) in its place. Runs each command under an inotify watch of the file and
// counts the times the file is opened.
// Usage: hostile_read_once MEIHUA FILE SCRATCH_DIR
#include <spawn.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <string>
#include <vector>

extern char** environ;

namespace {

// Opens of the watched file while `argv` runs; -1 when it cannot be run or fails.
int opens_during(int in, const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  int status = 0;
  ::waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "%s %s exited with status %d\n", argv[0].c_str(), argv[1].c_str(), status);
    return -1;
  }
  int opens = 0;
  alignas(inotify_event) char buf[4096];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n <= 0) break;
    for (ssize_t at = 0; at < n;) {
      const auto* e = reinterpret_cast<const inotify_event*>(buf + at);
      if (e->mask & IN_OPEN) ++opens;
      at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
    }
  }
  return opens;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: hostile_read_once MEIHUA FILE SCRATCH_DIR\n");
    return 2;
  }
  const std::string meihua = argv[1], file = argv[2], scratch = argv[3];
  const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  if (in < 0 || ::inotify_add_watch(in, file.c_str(), IN_OPEN) < 0) {
    std::perror("inotify");
    return 1;
  }
  const std::vector<std::vector<std::string>> commands = {
      {meihua, "validate", file},
      {meihua, "export", file, "--bvh", scratch + "/once.bvh", "--frames", "0:9"},
  };
  int failures = 0;
  for (const auto& c : commands) {
    const int opens = opens_during(in, c);
    std::printf("meihua %s: opened the file %d time(s)\n", c[1].c_str(), opens);
    if (opens != 1) ++failures;
  }
  return failures == 0 ? 0 : 1;
}
