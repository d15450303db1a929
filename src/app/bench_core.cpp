// `meihua bench` section "core": one ease evaluation, one limb IK solve, whole-skeleton
// FK: median of a few repeats, in thread CPU time (src/perf/timing.h), so other processes
// on a shared machine do not inflate the figures.
#include "app/command.h"
#include "perf/fixtures.h"
#include "perf/timing.h"
#include "core/anim/easing.h"
#include "core/anim/ik.h"
#include "core/anim/rig.h"

#include <vector>

namespace meihua::app {
namespace {

// Results go through here so the optimiser cannot drop the work.
volatile double g_sink = 0.0;

template <class Body>
double median_ns_per_call(int repeats, int calls, Body&& body) {
  body(calls / 10 + 1);  // warm-up
  return bench::median_seconds(repeats, [&] { body(calls); }) * 1e9 / calls;
}

void bench_core(nlohmann::json& report, const BenchOptions& options) {
  const int repeats = options.quick ? 3 : 5;
  const int scale = options.quick ? 10 : 1;

  // Ease: typical handle pairs, u varied so nothing is constant-folded.
  const std::vector<Ease> eases = bench::typical_eases();
  const std::vector<float> us = bench::ease_fractions(1024, 3);
  report["ease_ns"] = median_ns_per_call(repeats, 400000 / scale, [&](int calls) {
    double acc = 0.0;
    for (int i = 0; i < calls; ++i) acc += static_cast<double>(ease(eases[i & 3], us[static_cast<size_t>(i) & 1023]));
    g_sink = g_sink + acc;
  });

  // IK: all four limbs with the default limits, as the timeline sampler calls it.
  const Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  bench::IkGoals goals[4], wild_goals[4];
  for (int l = 0; l < 4; ++l) {
    goals[l] = bench::natural_ik_goals(skeleton, kLimbs[static_cast<size_t>(l)], 256);
    wild_goals[l] = bench::natural_ik_goals(skeleton, kLimbs[static_cast<size_t>(l)], 256, true);
  }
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
      // "wild": the end joint turned far past its limits, so no swivel satisfies them.
      const bench::IkGoals& set = wild ? wild_goals[l] : goals[l];
      job.limb = set.limb;
      job.parent_model = set.parent;
      job.goal_position = set.positions[g];
      job.goal_rotation = set.rotations[g];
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
  const std::vector<Transform> fk_pose = bench::bent_pose(skeleton, 3);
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
