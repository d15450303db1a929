// libFuzzer harness: the performance-file loader (JSON parse with positions, reading,
// the checks of meaning) on arbitrary bytes. Beyond "no crash, no sanitizer report" it
// checks what the loader promises: a refused file has located errors, and a file that
// loads saves to canonical text that loads to the same canonical text again.
#include "core/io/performance_io.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const meihua::PerformanceLoadResult r = meihua::parse_performance(text, "fuzz.json");
  if (!r.ok()) {
    if (r.errors.empty()) {
      std::fprintf(stderr, "refused without an error\n");
      std::abort();
    }
    for (const meihua::PerformanceError& e : r.errors) {
      if (e.message.empty()) std::abort();
    }
    return 0;
  }
  const std::string saved = meihua::performance_to_json(*r.performance);
  const meihua::PerformanceLoadResult again = meihua::parse_performance(saved, "saved.json");
  if (!again.ok()) {
    std::fprintf(stderr, "saved text does not load: %s\n", again.errors.front().to_string().c_str());
    std::abort();
  }
  if (meihua::performance_to_json(*again.performance) != saved) {
    std::fprintf(stderr, "load -> save -> load -> save is not byte-stable\n");
    std::abort();
  }
  return 0;
}
