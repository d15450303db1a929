// `meihua validate FILE`: check a performance file. Prints `ok` (exit 0) or every
// located error, one per line as `file:line:col: /json/pointer: what` (exit 2).
#include "app/command.h"
#include "core/performance_io.h"

#include <cstdio>

namespace meihua::app {
namespace {

int run_validate(const std::string& path) {
  const PerformanceLoadResult r = load_performance(path);
  if (r.ok()) {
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
