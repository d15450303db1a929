// meihua app: starting external programs (ffmpeg, sbatch, squeue) without a shell.
//
// The program gets an argument vector (posix_spawnp), so no character of a file name is
// ever interpreted: a path with an apostrophe, a space or "$(...)" is passed as it is.
#pragma once

#include <string>
#include <vector>

namespace meihua::app {

// Whether `name` is an executable file in one of the folders of $PATH (or, when it
// contains a '/', at that path).
bool find_program(const std::string& name);

// Runs argv[0] (looked up in $PATH) with `argv`, waits for it and returns its exit status
// (128 + signal number when a signal ended it). -1 when it could not be started;
// `error` then says why.
int run_program(const std::vector<std::string>& argv, std::string* error);

// run_program() that also collects what the program writes to stdout and stderr (each
// cut at `max_bytes`; the rest is read and dropped so the program never blocks on a full
// pipe). Its stdin is /dev/null.
int run_program_capture(const std::vector<std::string>& argv, std::string* out, std::string* err, std::string* error,
                        size_t max_bytes = 1 << 20);
// The resources a finished program used (its own, from wait4).
struct ProgramUsage {
  double cpu_seconds = 0.0;  // user + system
  double peak_mb = 0.0;      // largest resident set, MiB
};
// run_program, also reporting what the program used when `usage` is given (then argv[0]
// must be a path: the program is forked and exec'd, not looked up); its standard output
// goes to /dev/null when `quiet`.
int run_program(const std::vector<std::string>& argv, std::string* error, ProgramUsage* usage, bool quiet);

}  // namespace meihua::app
