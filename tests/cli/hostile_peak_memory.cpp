// Runs a command and checks its peak resident memory against a multiple of a file's size:
// the loader's promise (at most 10 times the file) on hostile shapes of file.
// Usage: hostile_peak_memory MAX_RATIO FILE EXPECTED_EXIT COMMAND [ARGS...]
// Prints the peak and the ratio; exits 1 when the command's exit differs or the peak is
// over MAX_RATIO x the size of FILE.
#include <spawn.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <vector>

extern char** environ;

int main(int argc, char** argv) {
  if (argc < 5) {
    std::fprintf(stderr, "usage: hostile_peak_memory MAX_RATIO FILE EXPECTED_EXIT COMMAND [ARGS...]\n");
    return 2;
  }
  const double max_ratio = std::atof(argv[1]);
  struct stat st {};
  if (::stat(argv[2], &st) != 0 || st.st_size <= 0) {
    std::perror(argv[2]);
    return 1;
  }
  const int want = std::atoi(argv[3]);
  std::vector<char*> args(argv + 4, argv + argc);
  args.push_back(nullptr);
  pid_t pid = 0;
  if (::posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) {
    std::perror(args[0]);
    return 1;
  }
  int status = 0;
  struct rusage ru {};
  if (::wait4(pid, &status, 0, &ru) != pid) {
    std::perror("wait4");
    return 1;
  }
  const double peak = static_cast<double>(ru.ru_maxrss) * 1024.0;  // kilobytes on Linux
  const double ratio = peak / static_cast<double>(st.st_size);
  std::printf("%s: peak %.1f MB for a %.1f MB file: %.2fx (at most %.1fx)\n", argv[4], peak / 1e6,
              static_cast<double>(st.st_size) / 1e6, ratio, max_ratio);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != want) {
    std::printf("exit status %d, want exit %d\n", status, want);
    return 1;
  }
  return ratio <= max_ratio ? 0 : 1;
}
