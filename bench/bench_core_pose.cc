// Google Benchmark study of pose sampling (issue 3): the whole SamplePoseJob and its
// parts, and the cost of a seek as the key count grows. `meihua bench --only pose`
// reports the headline figures.
#include "core/ik.h"
#include "core/sampler.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace meihua {
namespace {

std::vector<double> random_times(double duration, size_t count) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0.0, duration);
  std::vector<double> t(count);
  for (double& x : t) x = u(rng);
  return t;
}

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
  const std::vector<double> times = random_times(perf.timeline.duration(), 4096);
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
  const std::vector<double> times = random_times(perf.timeline.duration(), 4096);
  size_t i = 0;
  for (auto _ : state) {
    const double t = times[i++ & 4095];
    for (const Track& track : perf.timeline.tracks) benchmark::DoNotOptimize(evaluate_track(track.keys, t, perf.g));
  }
}
BENCHMARK(BM_EvaluateTracks)->Arg(10)->Arg(10000);

// One limb solve (a leg standing on a pole), as the sampler calls it.
void BM_LimbIk(benchmark::State& state) {
  const Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  pose[joint::pelvis].translation = {0.0f, 2.0f, 0.0f};
  IkResult result;
  LimbIkJob job;
  job.skeleton = &skeleton;
  job.limb = state.range(0) ? Limb::left_leg : Limb::left_arm;
  job.parent_model = state.range(0) ? pose[joint::pelvis].matrix() : glm::mat4(1.0f);
  job.goal_position = state.range(0) ? glm::vec3(0.1f, 1.28f, 0.05f) : glm::vec3(0.3f, 1.2f, 0.4f);
  job.pose = pose;
  job.result = &result;
  job.apply_limits = true;
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(pose[joint::left_knee]);
  }
}
BENCHMARK(BM_LimbIk)->Arg(1)->Arg(0)->ArgName("leg");

// Forward kinematics of the 21-joint skeleton.
void BM_LocalToModel(benchmark::State& state) {
  const Skeleton skeleton;
  const std::vector<Transform> pose = bind_pose(skeleton);
  std::vector<glm::mat4> model(kJointCount);
  LocalToModelJob job{skeleton.parents(), pose, glm::mat4(1.0f), model};
  for (auto _ : state) {
    job.run();
    benchmark::DoNotOptimize(model[joint::left_toe]);
  }
}
BENCHMARK(BM_LocalToModel);

}  // namespace
}  // namespace meihua

BENCHMARK_MAIN();
