// meihua app: starting external programs (ffmpeg, sbatch, scontrol) without a shell.
//
// The program gets an argument vector (fork + execv of the path found in $PATH), so no
// character of a file name is ever interpreted: a path with an apostrophe, a space or
// "$(...)" is passed as it is. The child ends with meihua on every path out: it is started
// with PR_SET_PDEATHSIG (SIGKILL when meihua dies, by any signal or exit, even SIGKILL),
// and a SIGINT, SIGTERM or SIGHUP that reaches meihua while it waits is passed on to the
// child, whatever `remove_on_signal` names is removed, and meihua then dies of that signal.
#pragma once

#include <string>
#include <vector>

namespace meihua::app {

// The executable file `name` is found as in $PATH (or, when it contains a '/', `name`
// itself when executable); "" when there is none.
std::string program_path(const std::string& name);
// Whether program_path(name) finds one.
bool find_program(const std::string& name);

// Runs argv[0] (looked up in $PATH) with `argv`, waits for it and returns its exit status
// (128 + signal number when a signal ended it). -1 when it could not be started;
// `error` then says why. `remove_on_signal` (may be ""): a file removed should a signal
// end meihua while the program runs (the temporary the program writes).
// `first_error_line` (may be null): the program's standard error is read through a pipe
// instead of shown, and its first non-empty line (ffmpeg's first error is the cause; what
// follows are consequences) is kept here, for a one-line message.
int run_program(const std::vector<std::string>& argv, std::string* error, const std::string& remove_on_signal = "",
                std::string* first_error_line = nullptr);

// Runs `argv` as run_program() does (no shell; stdin /dev/null) and collects what it
// writes to stdout and stderr (each cut at `max_bytes`; the rest is read and dropped so
// the program never blocks on a full pipe). For short commands (sbatch, scontrol).
int run_program_capture(const std::vector<std::string>& argv, std::string* out, std::string* err, std::string* error,
                        size_t max_bytes = 1 << 20);

// The resources a finished program used (its own, from wait4).
struct ProgramUsage {
  double cpu_seconds = 0.0;  // user + system
  double peak_mb = 0.0;      // largest resident set, MiB
};
// Runs `argv` and reports what the program used (argv[0] must be a path: the program is
// forked and exec'd, so its peak memory is its own and not this process's); its standard
// output goes to /dev/null when `quiet`. For measurements (meihua bench).
int run_program(const std::vector<std::string>& argv, std::string* error, ProgramUsage* usage, bool quiet);

}  // namespace meihua::app
