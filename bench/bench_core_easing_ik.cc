// Google Benchmark: one ease evaluation, one limb IK solve, whole-skeleton FK, on the
// fixtures `meihua bench` (section core) uses (src/perf/fixtures.h).
#include "perf/fixtures.h"

#include <benchmark/benchmark.h>

#include <algorithm>
#include <string>
#include <vector>

namespace meihua {
namespace {

std::vector<float> u_samples() { return bench::ease_fractions(1024, 1); }

void BM_Ease(benchmark::State& state) {
  const Ease e = Ease::handles(static_cast<float>(state.range(0)) / 100.0f, static_cast<float>(state.range(1)) / 100.0f);
  const std::vector<float> us = u_samples();
  size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ease(e, us[i++ & 1023]));
  }
  state.SetLabel("h1=" + std::to_string(e.h1()) + " h2=" + std::to_string(e.h2()));
}
BENCHMARK(BM_Ease)->Args({42, 42})->Args({42, 0})->Args({0, 0})->Args({100, 100})->Args({100, 0})->Args({17, 83});

void BM_EaseFreeHandles(benchmark::State& state) {
  const Ease e{0.2f, 0.4f, 0.7f, 1.3f};
  const std::vector<float> us = u_samples();
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(ease(e, us[i++ & 1023]));
}
BENCHMARK(BM_EaseFreeHandles);

void run_ik(benchmark::State& state, Limb limb, bool limits, bool wild) {
  const Skeleton skeleton;
  const bench::IkGoals goals = bench::natural_ik_goals(skeleton, limb, 256, wild);
  std::vector<Transform> pose = bind_pose(skeleton);
  IkResult result;
  LimbIkJob job = bench::ik_job(skeleton, goals, pose, limits, &result);
  size_t i = 0;
  int limited = 0;
  for (auto _ : state) {
    job.goal_position = goals.positions[i & 255];
    job.goal_rotation = goals.rotations[i & 255];
    ++i;
    benchmark::DoNotOptimize(job.run());
    limited += result.limited ? 1 : 0;
    benchmark::ClobberMemory();
  }
  state.counters["limited_share"] = static_cast<double>(limited) / static_cast<double>(std::max<size_t>(i, 1));
}

void BM_IkSolve(benchmark::State& state) { run_ik(state, Limb::left_leg, false, false); }
void BM_IkSolveArm(benchmark::State& state) { run_ik(state, Limb::right_arm, false, false); }
void BM_IkSolveLimits(benchmark::State& state) { run_ik(state, Limb::left_leg, true, false); }
void BM_IkSolveLimitsWildGoals(benchmark::State& state) { run_ik(state, Limb::left_leg, true, true); }
BENCHMARK(BM_IkSolve);
BENCHMARK(BM_IkSolveArm);
BENCHMARK(BM_IkSolveLimits);
BENCHMARK(BM_IkSolveLimitsWildGoals);

void BM_LocalToModel(benchmark::State& state) {
  const Skeleton skeleton;
  const std::vector<Transform> pose = bench::bent_pose(skeleton, 3);
  std::vector<glm::mat4> model(kJointCount);
  const LocalToModelJob job{skeleton.parents(), pose, glm::mat4(1.0f), model};
  for (auto _ : state) {
    benchmark::DoNotOptimize(job.run());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * kJointCount);
}
BENCHMARK(BM_LocalToModel);

}  // namespace
}  // namespace meihua

BENCHMARK_MAIN();
