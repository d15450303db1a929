// `meihua validate FILE`: check a performance file. Prints `ok` (exit 0) or every
// located error, one per line as `file:line:col: /json/pointer: what` (exit 2); a named
// audio file that is missing or does not decode is such an error too.
#include "app/command.h"
#include "audio/performance_audio.h"
#include "core/io/performance_io.h"
#include "core/choreography/routine_check.h"

#include <cstdio>

namespace meihua::app {
namespace {

int run_validate(const std::string& path) {
  // The file is read once: the checks below locate their errors in the same text.
  std::string text;
  const PerformanceLoadResult r = load_performance(path, &text);
  // A routine jump its v0 cannot make (found by planning the routine) is an error too.
  const std::vector<PerformanceError> jumps = r.ok() ? check_routine_jumps(*r.performance, path, text)
                                                     : std::vector<PerformanceError>{};
  for (const PerformanceError& e : jumps) std::fprintf(stderr, "%s\n", e.to_string().c_str());
  if (!jumps.empty()) return kExitUsage;
  if (r.ok()) {
    // The drum the file names must decode too; the rest of the file is fine either way.
    if (const auto a = audio::load_performance_audio(*r.performance, path); a.named() && !a.ok()) {
      std::fprintf(stderr, "%s\n", a.error->to_string().c_str());
      return kExitUsage;
    }
    std::printf("ok\n");
    return kExitOk;
  }
  for (const PerformanceError& e : r.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
  return kExitUsage;
}

const bool registered = register_command({"validate", "Check a performance file: `ok`, or its errors with line:col",
    [](CLI::App& sub) {
      auto path = std::make_shared<std::string>();
      sub.add_option("file", *path, "The performance file (JSON)")
          ->required()
          ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("the file name is empty") : std::string(); },
                                 "FILE"));
      return [=] { return run_validate(*path); };
    }, 55});

}  // namespace
}  // namespace meihua::app
