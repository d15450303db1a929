// Google Benchmark: one ease evaluation, one limb IK solve, whole-skeleton FK.
#include "core/easing.h"
#include "core/ik.h"
#include "core/rig.h"

#include <benchmark/benchmark.h>

#include <random>
#include <vector>

namespace meihua {
namespace {

std::vector<float> u_samples() {
  std::vector<float> us(1024);
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (float& x : us) x = u(rng);
  return us;
}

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

// Goals for one limb on a moving body: reachable, random orientation near the
// natural one so that `limited` is rare unless asked for.
struct IkCase {
  Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  std::vector<glm::vec3> goals;
  std::vector<glm::quat> rotations;
  glm::mat4 parent{1.0f};

  explicit IkCase(Limb limb, bool wild_rotation) {
    const LimbJoints lj = limb_joints(limb);
    parent = skeleton.bind_model()[static_cast<size_t>(lj.parent)];
    const glm::vec3 root = skeleton.bind_position(lj.root);
    const float reach = skeleton.bone_length(lj.mid) + skeleton.bone_length(lj.end);
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < 256; ++i) {
      const glm::vec3 rest = is_leg(limb) ? glm::vec3(0, -1, 0) : glm::vec3(limb_side(limb) == Side::left ? 1.0f : -1.0f, 0, 0);
      const glm::vec3 dir = glm::normalize(rest + 0.5f * glm::vec3(u(rng), u(rng), u(rng)));
      goals.push_back(root + dir * reach * (0.6f + 0.35f * (u(rng) * 0.5f + 0.5f)));
      rotations.push_back(wild_rotation ? glm::normalize(glm::quat(u(rng), u(rng), u(rng), u(rng)))
                                        : glm::angleAxis(0.2f * u(rng), glm::vec3(0, 0, 1)));
    }
  }
};

void run_ik(benchmark::State& state, Limb limb, bool limits, bool wild_rotation) {
  IkCase c(limb, wild_rotation);
  IkResult result;
  LimbIkJob job;
  job.skeleton = &c.skeleton;
  job.limb = limb;
  job.parent_model = c.parent;
  job.apply_limits = limits;
  job.pose = c.pose;
  job.result = &result;
  size_t i = 0;
  int limited = 0;
  for (auto _ : state) {
    job.goal_position = c.goals[i & 255];
    job.goal_rotation = c.rotations[i & 255];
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
  std::vector<Transform> pose = bind_pose(skeleton);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (Transform& t : pose) t.rotation = glm::normalize(glm::quat(1.0f, 0.3f * u(rng), 0.3f * u(rng), 0.3f * u(rng)));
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
