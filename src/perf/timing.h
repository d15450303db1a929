// meihua perf: timing, shared by `meihua bench` and the Google Benchmark
// binaries in bench/ (docs/design.md §9.1).
#pragma once

#include <time.h>

#include <algorithm>
#include <vector>

namespace meihua::bench {

// CPU time of the calling thread, seconds: one core's work, which other processes taking
// turns on a busy shared machine do not inflate.
inline double thread_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// CPU time of every thread of this process, seconds (lavapipe's worker threads too).
inline double process_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Median of `v` (0 for an empty list).
inline double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

// Median thread-CPU seconds of `runs` calls of f, after one warm-up call (which also
// page-faults outputs in).
template <typename F>
double median_seconds(int runs, F&& f) {
  f();
  std::vector<double> t;
  for (int r = 0; r < runs; ++r) {
    const double t0 = thread_seconds();
    f();
    t.push_back(thread_seconds() - t0);
  }
  return median(std::move(t));
}

}  // namespace meihua::bench
