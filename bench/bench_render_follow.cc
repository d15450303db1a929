// Google Benchmark study of the follow camera of `meihua render --camera follow`
// (render/scene.h follow_camera_at, docs/design.md §8.4): the camera at a frame's time is
// the Gaussian-weighted mean of the performer framed at 91 instants around it, so it costs
// 91 pose samples a frame instead of one filter step.
#include "perf/fixtures.h"
#include "render/performance_scene.h"

#include <benchmark/benchmark.h>

#include <vector>

namespace meihua::render {
namespace {

// Calls `camera` (a PerformanceScene camera of a time) once per iteration, at the demo's
// frame times in turn.
template <typename Camera>
void time_cameras(benchmark::State& state, Camera camera) {
  const PerformanceScene scene;
  const float aspect = 16.0f / 9.0f;
  const OrbitCamera from = scene.frame(0.0, aspect).camera;
  const std::vector<double> times = bench::frame_times(scene.performance());
  size_t i = 0;
  for (auto _ : state) {
    const OrbitCamera cam = camera(scene, times[i], from, aspect);
    i = i + 1 == times.size() ? 0 : i + 1;
    benchmark::DoNotOptimize(cam.target);
  }
}

// One follow camera per rendered frame, playing the built-in demo at its fps.
void BM_FollowCamera(benchmark::State& state) {
  time_cameras(state, [](const PerformanceScene& s, double t, const OrbitCamera& from, float aspect) {
    return s.follow_camera(t, from, aspect);
  });
}
BENCHMARK(BM_FollowCamera)->Unit(benchmark::kMicrosecond);

// The framed performer at one instant: one pose sample and its bounds (the window's unit).
void BM_FramedPerformer(benchmark::State& state) {
  time_cameras(state, [](const PerformanceScene& s, double t, const OrbitCamera& from, float aspect) {
    return s.framed_performer(t, from, aspect);
  });
}
BENCHMARK(BM_FramedPerformer)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace meihua::render

BENCHMARK_MAIN();
