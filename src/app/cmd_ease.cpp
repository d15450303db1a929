// `meihua ease H1 H2 [--samples N] [--json]`: the pinned timing curve
// cubic-bezier(h1, 0, 1 - h2, 1) sampled at N + 1 evenly spaced u in [0, 1].
#include "app/command.h"
#include "core/anim/easing.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

namespace meihua::app {
namespace {

constexpr int kMaxSamples = 1000000;

double parse_handle(const std::string& name, const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (text.empty() || end == begin || *end != '\0' || errno == ERANGE || !std::isfinite(v) || v < 0.0 || v > 1.0) {
    throw CommandError(kExitUsage, "ease: handle " + name + " '" + text +
                                       "' is not a number in [0, 1] (a fraction of the key interval)");
  }
  return v;
}

int run_ease(const std::string& h1_text, const std::string& h2_text, int samples, bool json) {
  const double h1 = parse_handle("H1", h1_text);
  const double h2 = parse_handle("H2", h2_text);
  if (samples < 1 || samples > kMaxSamples) {
    throw CommandError(kExitUsage, "ease: --samples " + std::to_string(samples) + " is out of range; use 1 to " +
                                       std::to_string(kMaxSamples));
  }
  // In double end to end: the handles as parsed, u as computed, the value as solved.
  auto value = [&](double u) { return ease_curve(h1, 0.0, 1.0 - h2, 1.0, u); };
  if (json) {
    nlohmann::json list = nlohmann::json::array();
    for (int i = 0; i <= samples; ++i) {
      const double u = static_cast<double>(i) / samples;
      list.push_back({u, value(u)});
    }
    print_json({{"h1", h1}, {"h2", h2}, {"samples", list}});
    return kExitOk;
  }
  std::printf("ease h1 %g h2 %g = cubic-bezier(%g, 0, %g, 1), %d samples\n", h1, h2, h1, 1.0 - h2, samples + 1);
  std::printf("  %10s  %10s\n", "u", "value");
  for (int i = 0; i <= samples; ++i) {
    const double u = static_cast<double>(i) / samples;
    std::printf("  %10.6f  %10.6f\n", u, value(u));
  }
  return kExitOk;
}

const bool registered = register_command({"ease", "Sample the Bezier easing curve of handles H1 H2 (docs/design.md §4)",
    [](CLI::App& sub) {
      auto h1 = std::make_shared<std::string>();
      auto h2 = std::make_shared<std::string>();
      auto samples = std::make_shared<int>(10);
      auto json = std::make_shared<bool>(false);
      sub.add_option("H1", *h1, "First handle: P1 = (H1, 0), in [0, 1]")->required();
      sub.add_option("H2", *h2, "Second handle: P2 = (1 - H2, 1), in [0, 1]")->required();
      sub.add_option("--samples", *samples, "Number of intervals: N + 1 samples (default 10)");
      sub.add_flag("--json", *json, "Print JSON {h1, h2, samples: [[u, value], ...]}");
      return [=] { return run_ease(*h1, *h2, *samples, *json); };
    }, 40});

}  // namespace
}  // namespace meihua::app
