// `meihua bench` section "pose": sampling the performer's pose (docs/design.md §5.6).
//   pose_eval_us        one SamplePoseJob (9 tracks, 4 limb IK solves, FK, lion head,
//                       contacts) per performer per frame, playing the built-in demo at
//                       its fps, microseconds on one core
//   pose_seek_10_us     one pose at a random time of a 10-key-per-track performance
//   pose_seek_10k_us    the same with 10 000 keys per track
//   seek_10k_over_10    their ratio (binary search: the goal is <= 2)
// The seeks use make_stepping_performance (the same motion at both key counts). Each
// figure is the median of several runs after a warm-up run, in thread CPU time, so other
// processes on a shared machine do not inflate it.
#include "app/command.h"
#include "perf/fixtures.h"
#include "perf/timing.h"
#include "core/choreography/demo_performance.h"
#include "core/anim/sampler.h"

#include <vector>

namespace meihua::app {
namespace {

// Microseconds per pose over `times`, repeated `passes` times per run.
double us_per_pose(const Performance& perf, const Skeleton& skeleton, const std::vector<double>& times, int passes,
                   int runs) {
  PoseSample pose;
  SamplePoseJob job;
  job.performance = &perf;
  job.skeleton = &skeleton;
  job.output = &pose;
  float sink = 0.0f;
  const double s = bench::median_seconds(runs, [&] {
    for (int p = 0; p < passes; ++p) {
      for (double t : times) {
        job.time = t;
        job.run();
        sink += pose.contacts[0].y;
      }
    }
  });
  // Keep the work observable so it is not optimised away.
  if (sink == 12345.678f) std::printf(" ");
  return s * 1e6 / (static_cast<double>(times.size()) * passes);
}

void bench_pose(nlohmann::json& report, const BenchOptions& options) {
  const Skeleton skeleton;
  const int runs = options.quick ? 3 : 7;

  // Playback: the demo, every frame.
  const Performance play = make_demo_performance();
  const std::vector<double> frames = bench::frame_times(play);
  report["pose_eval_us"] = us_per_pose(play, skeleton, frames, options.quick ? 1 : 10, runs);

  // Seeks: the same motion with 10 and 10 000 keys per track, at random times of each.
  const Performance few = make_stepping_performance(10);
  const Performance many = make_stepping_performance(10000);
  const size_t count = options.quick ? 2000 : 20000;
  const double seek_few = us_per_pose(few, skeleton, bench::random_times(few.timeline.duration(), count, 1), 1, runs);
  const double seek_many = us_per_pose(many, skeleton, bench::random_times(many.timeline.duration(), count, 2), 1, runs);
  report["pose_seek_10_us"] = seek_few;
  report["pose_seek_10k_us"] = seek_many;
  report["seek_10k_over_10"] = seek_many / seek_few;
}

const bool registered = register_bench("pose", bench_pose, 20);

}  // namespace
}  // namespace meihua::app
