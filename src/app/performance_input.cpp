#include "app/performance_input.h"

#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"

#include <cstdio>

namespace meihua::app {

std::optional<Performance> load_performance_or_demo(const std::string& file, std::string* text) {
  if (file.empty()) return make_demo_performance();
  PerformanceLoadResult r = load_performance(file, text);
  if (!r.ok()) {
    for (const PerformanceError& e : r.errors) std::fprintf(stderr, "%s\n", e.to_string().c_str());
    return std::nullopt;
  }
  return std::move(*r.performance);
}

}  // namespace meihua::app
