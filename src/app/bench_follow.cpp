// `meihua bench` section "follow": the follow camera of `render --camera follow`
// (render/scene.h follow_camera_at), which smooths the framed performer over a window of
// the motion around each frame's time instead of carrying state from frame to frame.
//   follow_camera_us    one follow camera (91 framed poses over +-0.75 s) per rendered
//                       frame, over every frame of the built-in demo at its fps,
//                       microseconds on one core (thread CPU time, median of runs)
#include "app/command.h"

#if MEIHUA_HAS_RENDER
#include "bench/lib/fixtures.h"
#include "bench/lib/timing.h"
#include "render/performance_scene.h"

#include <vector>

namespace meihua::app {
namespace {

void bench_follow(nlohmann::json& report, const BenchOptions& options) {
  const render::PerformanceScene scene;
  const float aspect = 16.0f / 9.0f;
  const render::OrbitCamera from = scene.frame(0.0, aspect).camera;
  std::vector<double> times = bench::frame_times(scene.performance());
  if (options.quick && times.size() > 120) times.resize(120);
  float sink = 0.0f;
  const double s = bench::median_seconds(options.quick ? 3 : 5, [&] {
    for (double t : times) sink += scene.follow_camera(t, from, aspect).distance;
  });
  if (sink == 12345.678f) std::printf(" ");  // keeps the work observable
  report["follow_camera_us"] = s * 1e6 / static_cast<double>(times.size());
}

const bool registered = register_bench("follow", bench_follow, 62);

}  // namespace
}  // namespace meihua::app
#endif
