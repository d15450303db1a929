// `meihua bench` section "costume": the lion costume's cloth chain (docs/design.md §5.8).
//   costume_step_us        simulating the chain for one frame of the demo at its fps (the
//                          substeps, the contacts and the two pose samples a frame's drive
//                          takes), microseconds on one core; the goal is <= 1000
//   costume_kept_mb_per_min  the memory the kept states take per minute of performance
// Played frame by frame over the whole demo (perf/fixtures.h: demo_costume), after the
// settling; the median of several runs in thread CPU time.
#include "app/command.h"
#include "core/choreography/demo_performance.h"
#include "perf/fixtures.h"
#include "perf/timing.h"

#include <vector>

namespace meihua::app {
namespace {

void bench_costume(nlohmann::json& report, const BenchOptions& options) {
  const Skeleton skeleton;
  const Performance demo = make_demo_performance();
  const std::vector<double> frames = bench::frame_times(demo);
  const bench::CostumeFixture fixture = bench::demo_costume(demo, skeleton);
  double kept_bytes = 0.0;
  std::vector<glm::vec3> points;
  float sink = 0.0f;
  // Each run plays a simulation of its own, built (and settled) before the timing.
  std::vector<CostumeSimulation> sims;
  const int runs = options.quick ? 3 : 5;
  for (int r = 0; r < runs + 1; ++r) sims.emplace_back(fixture.spec, fixture.drive);
  int next = 0;
  const double s = bench::median_seconds(runs, [&] {
    CostumeSimulation& sim = sims[static_cast<size_t>(next++)];
    for (double t : frames) {
      sim.at(t, points);
      sink += points.back().y;
    }
    kept_bytes = static_cast<double>(sim.memory_bytes());
  });
  if (sink == 12345.678f) std::printf(" ");
  report["costume_step_us"] = s * 1e6 / static_cast<double>(frames.size());
  report["costume_kept_mb_per_min"] = kept_bytes / (1 << 20) * 60.0 / demo.timeline.duration();
}

const bool registered = register_bench("costume", bench_costume, 25);

}  // namespace
}  // namespace meihua::app
