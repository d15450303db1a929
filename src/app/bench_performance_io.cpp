// `meihua bench` section "load": how fast and how lean the performance-file loader is.
//
//   load_file_mb          size of the test file (the demo repeated to ~20 MB, 1 MB quick)
//   load_mb_per_s         load_performance() of it from disk: parse, locate, check (best of
//                         3), over the CPU time of the loading thread (the machine may be
//                         shared; load_wall_mb_per_s is the same over wall time)
//   load_peak_memory_ratio  peak resident memory a load adds (text read included), over
//                           the file's size
//   save_mb_per_s         save_performance() of it (canonical text, check, safe write)
// Goals: load_mb_per_s >= 30 and load_peak_memory_ratio <= 10.
#include "app/command.h"
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"

#include <malloc.h>
#include <sys/resource.h>
#include <time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace meihua::app {
namespace {

// The demo, its keys and jumps repeated back to back (each copy shifted past the last)
// until the canonical text reaches `target_bytes`. Every copy is as valid as the demo.
Performance long_performance(size_t target_bytes) {
  Performance demo = make_demo_performance();
  if (demo.timeline.key_count() == 0) {
    if (auto e = generate_timeline(demo)) throw CommandError(kExitFailure, "bench load: the demo does not generate");
  }
  Performance p = demo;
  const double period = demo.timeline.duration() + 1.0;
  const size_t demo_bytes = performance_to_json(demo).size();
  const size_t copies = std::max<size_t>(1, target_bytes / std::max<size_t>(1, demo_bytes));
  for (size_t c = 1; c < copies; ++c) {
    const double shift = period * static_cast<double>(c);
    for (int t = 0; t < kTrackCount; ++t) {
      const TrackId id = static_cast<TrackId>(t);
      auto& keys = p.timeline.track(id).keys;
      if (!keys.empty()) keys.back().interp = Interp::bezier;  // no flight across copies
      for (Key k : demo.timeline.track(id).keys) {
        k.time += shift;
        keys.push_back(k);
      }
    }
    for (JumpSpan j : demo.timeline.jumps) {
      j.anticipate_start += shift;
      j.takeoff += shift;
      j.landing += shift;
      j.recover_end += shift;
      p.timeline.jumps.push_back(j);
    }
  }
  return p;
}

long status_kb(const char* field) {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind(field, 0) == 0) return std::strtol(line.c_str() + std::strlen(field), nullptr, 10);
  }
  return -1;
}

// Peak resident memory one load_performance(path) adds, in bytes (-1 if unknown): the
// heap is trimmed (main() tells glibc to keep what is freed), the peak is reset to the
// present (writing 5 to /proc/self/clear_refs), and VmHWM read after the load.
double load_peak_bytes(const std::string& path) {
  malloc_trim(0);
  {
    std::ofstream clear("/proc/self/clear_refs");
    clear << "5";
    if (!clear) return -1.0;
  }
  const long before = status_kb("VmRSS:");
  const PerformanceLoadResult r = load_performance(path);
  const long peak = status_kb("VmHWM:");
  if (!r.ok() || before < 0 || peak <= before) return -1.0;
  return static_cast<double>(peak - before) * 1024.0;
}

double thread_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_nsec) * 1e-9;
}

void bench_load(nlohmann::json& report, const BenchOptions& options) {
  const Performance p = long_performance(options.quick ? (1u << 20) : (20u << 20));
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("meihua-bench-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "long.json").string();
  using clock = std::chrono::steady_clock;

  double best_save = 1e30;
  for (int i = 0; i < (options.quick ? 1 : 3); ++i) {
    const auto t0 = clock::now();
    if (auto e = save_performance(p, path)) throw CommandError(kExitFailure, "bench load: " + e->message);
    best_save = std::min(best_save, std::chrono::duration<double>(clock::now() - t0).count());
  }
  const double mb = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  const double peak = load_peak_bytes(path);  // first, before timed loads leave garbage

  double best_load = 1e30, best_load_cpu = 1e30;
  for (int i = 0; i < (options.quick ? 1 : 3); ++i) {
    const auto t0 = clock::now();
    const double c0 = thread_seconds();
    const PerformanceLoadResult r = load_performance(path);
    best_load_cpu = std::min(best_load_cpu, thread_seconds() - c0);
    best_load = std::min(best_load, std::chrono::duration<double>(clock::now() - t0).count());
    if (!r.ok()) throw CommandError(kExitFailure, "bench load: the long file does not load: " + r.errors[0].to_string());
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);

  report["load_file_mb"] = mb;
  report["load_mb_per_s"] = mb / best_load_cpu;
  report["load_wall_mb_per_s"] = mb / best_load;
  report["load_peak_memory_ratio"] = peak > 0.0 ? peak / (mb * 1e6) : -1.0;
  report["save_mb_per_s"] = mb / best_save;
}

const bool registered = register_bench("load", bench_load, 5);

}  // namespace
}  // namespace meihua::app
