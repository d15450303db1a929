// Google Benchmark study of pose sampling (docs/design.md §5.6): the whole SamplePoseJob
// and the track evaluations, and the cost of a seek as the key count grows. `meihua bench
// --only pose` reports the headline figures; the limb IK and FK alone are in
// bench_core_easing_ik.cc.
#include "perf/fixtures.h"
#include "core/anim/sampler.h"

#include <benchmark/benchmark.h>

#include <vector>

namespace meihua {
namespace {

// Playback at 30 fps: consecutive frames.
void BM_SamplePose(benchmark::State& state) {
  const Skeleton skeleton;
  const Performance perf = make_stepping_performance(41);
  PoseSample pose;
  SamplePoseJob job{&perf, &skeleton, 0.0, state.range(0) != 0, &pose};
  int frame = 0;
  const int frames = frame_count(perf.timeline.duration(), 30.0);
  for (auto _ : state) {
    job.time = frame / 30.0;
    frame = frame + 1 == frames ? 0 : frame + 1;
    job.run();
    benchmark::DoNotOptimize(pose.model[joint::left_toe]);
  }
}
BENCHMARK(BM_SamplePose)->Arg(1)->Arg(0)->ArgName("limits");

// A pose at a random time of a performance with N keys per track.
void BM_SeekPose(benchmark::State& state) {
  const Skeleton skeleton;
  const Performance perf = make_stepping_performance(static_cast<int>(state.range(0)));
  const std::vector<double> times = bench::random_times(perf.timeline.duration(), 4096, 1);
  PoseSample pose;
  SamplePoseJob job{&perf, &skeleton, 0.0, true, &pose};
  size_t i = 0;
  for (auto _ : state) {
    job.time = times[i++ & 4095];
    job.run();
    benchmark::DoNotOptimize(pose.model[joint::left_toe]);
  }
}
BENCHMARK(BM_SeekPose)->Arg(10)->Arg(100)->Arg(1000)->Arg(10000);

// The nine track evaluations alone at a random time (binary search + ease).
void BM_EvaluateTracks(benchmark::State& state) {
  const Performance perf = make_stepping_performance(static_cast<int>(state.range(0)));
  const std::vector<double> times = bench::random_times(perf.timeline.duration(), 4096, 1);
  size_t i = 0;
  for (auto _ : state) {
    const double t = times[i++ & 4095];
    for (const Track& track : perf.timeline.tracks) benchmark::DoNotOptimize(evaluate_track(track.keys, t, perf.g));
  }
}
BENCHMARK(BM_EvaluateTracks)->Arg(10)->Arg(10000);

}  // namespace
}  // namespace meihua

BENCHMARK_MAIN();
