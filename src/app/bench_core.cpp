// `meihua bench` section "core": one ease evaluation, one limb IK solve, whole-skeleton
// FK: median of a few repeats, in thread CPU time (app/bench_timing.h), so other processes
// on a shared machine do not inflate the figures.
#include "app/bench_timing.h"
#include "app/command.h"
#include "core/easing.h"
#include "core/ik.h"
#include "core/rig.h"

#include <algorithm>
#include <random>
#include <vector>

namespace meihua::app {
namespace {

// Results go through here so the optimiser cannot drop the work.
volatile double g_sink = 0.0;

template <class Body>
double median_ns_per_call(int repeats, int calls, Body&& body) {
  body(calls / 10 + 1);  // warm-up
  return median_seconds(repeats, [&] { body(calls); }) * 1e9 / calls;
}

// Goals the timeline produces: reachable, the end joint continuing the lower bone.
struct IkGoals {
  std::vector<glm::vec3> positions;
  std::vector<glm::quat> rotations;
};

IkGoals natural_goals(const Skeleton& skeleton, Limb limb, int count) {
  IkGoals goals;
  const LimbJoints lj = limb_joints(limb);
  const glm::vec3 root = skeleton.bind_position(lj.root);
  const float reach = skeleton.bone_length(lj.mid) + skeleton.bone_length(lj.end);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Transform> pose = bind_pose(skeleton);
  std::vector<glm::mat4> model(kJointCount);
  for (int i = 0; i < count; ++i) {
    const glm::vec3 rest = is_leg(limb) ? glm::vec3(0, -1, 0.2f) : glm::vec3(limb_side(limb) == Side::left ? 0.3f : -0.3f, -0.2f, 1);
    const glm::vec3 dir = glm::normalize(rest + 0.4f * glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 goal = root + dir * reach * (0.65f + 0.3f * (0.5f + 0.5f * u(rng)));
    LimbIkJob job;
    job.skeleton = &skeleton;
    job.limb = limb;
    job.parent_model = skeleton.bind_model()[static_cast<size_t>(lj.parent)];
    job.goal_position = goal;
    job.apply_limits = false;
    job.pose = pose;
    job.run();
    LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
    goals.positions.push_back(goal);
    goals.rotations.push_back(glm::normalize(glm::quat_cast(glm::mat3(model[static_cast<size_t>(lj.mid)]))));
  }
  return goals;
}

void bench_core(nlohmann::json& report, const BenchOptions& options) {
  const int repeats = options.quick ? 3 : 5;
  const int scale = options.quick ? 10 : 1;

  // Ease: typical handle pairs, u varied so nothing is constant-folded.
  const Ease eases[4] = {Ease::ease_in_out(), Ease::ease_in(), Ease::handles(0.2f, 0.7f), Ease::ease_out()};
  std::vector<float> us(1024);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (float& x : us) x = unit(rng);
  report["ease_ns"] = median_ns_per_call(repeats, 400000 / scale, [&](int calls) {
    double acc = 0.0;
    for (int i = 0; i < calls; ++i) acc += static_cast<double>(ease(eases[i & 3], us[static_cast<size_t>(i) & 1023]));
    g_sink = g_sink + acc;
  });

  // IK: all four limbs with the default limits, as the timeline sampler calls it.
  const Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  IkGoals goals[4];
  for (int l = 0; l < 4; ++l) goals[l] = natural_goals(skeleton, kLimbs[static_cast<size_t>(l)], 256);
  IkResult result;
  int limited = 0, solves = 0;
  auto solve_all = [&](int calls, bool limits, bool wild) {
    double acc = 0.0;
    LimbIkJob job;
    job.skeleton = &skeleton;
    job.pose = pose;
    job.result = &result;
    job.apply_limits = limits;
    for (int i = 0; i < calls; ++i) {
      const int l = i & 3;
      const size_t g = static_cast<size_t>(i >> 2) & 255;
      job.limb = kLimbs[static_cast<size_t>(l)];
      job.parent_model = skeleton.bind_model()[static_cast<size_t>(limb_joints(job.limb).parent)];
      job.goal_position = goals[l].positions[g];
      // "wild": the end joint turned far past its limits, so no swivel satisfies them.
      job.goal_rotation = wild ? goals[l].rotations[g] * glm::angleAxis(2.5f, glm::vec3(0.0f, 0.0f, 1.0f)) : goals[l].rotations[g];
      job.run();
      acc += static_cast<double>(result.effector.x);
      limited += result.limited ? 1 : 0;
      ++solves;
    }
    g_sink = g_sink + acc;
  };
  report["ik_solve_ns"] = median_ns_per_call(repeats, 100000 / scale, [&](int calls) { solve_all(calls, true, false); });
  report["ik_limited_share"] = solves > 0 ? static_cast<double>(limited) / solves : 0.0;
  report["ik_solve_no_limits_ns"] = median_ns_per_call(repeats, 100000 / scale, [&](int calls) { solve_all(calls, false, false); });
  limited = solves = 0;
  report["ik_solve_infeasible_ns"] = median_ns_per_call(repeats, 10000 / scale, [&](int calls) { solve_all(calls, true, true); });
  report["ik_infeasible_limited_share"] = solves > 0 ? static_cast<double>(limited) / solves : 0.0;

  // FK: the whole skeleton, local to model.
  std::vector<Transform> fk_pose = bind_pose(skeleton);
  for (Transform& t : fk_pose) t.rotation = glm::normalize(glm::quat(1.0f, 0.2f * unit(rng), 0.2f * unit(rng), 0.2f * unit(rng)));
  std::vector<glm::mat4> model(kJointCount);
  const LocalToModelJob fk{skeleton.parents(), fk_pose, glm::mat4(1.0f), model};
  report["fk_us"] = median_ns_per_call(repeats, 50000 / scale, [&](int calls) {
    double acc = 0.0;
    for (int i = 0; i < calls; ++i) {
      fk.run();
      acc += static_cast<double>(model[static_cast<size_t>(i) % kJointCount][3][0]);
    }
    g_sink = g_sink + acc;
  }) / 1000.0;
}

const bool registered = register_bench("core", bench_core, 10);

}  // namespace
}  // namespace meihua::app
