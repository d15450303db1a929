// `meihua demo [--write FILE] [--out DIR] [--display]`: the built-in demo performance.
// --write saves it as a performance file; --out renders it headless; --display opens
// the editor on it. With none, prints a short tour of the rig, IK and easing.
#include "app/command.h"
#include "core/easing.h"
#include "core/ik.h"
#include "core/rig.h"

#include <cstdio>

namespace meihua::app {
namespace {

void print_tour() {
  const Skeleton skeleton;
  std::printf("meihua demo: the performer rig (height %.2f m, %d joints)\n", skeleton.proportions().height, kJointCount);
  for (Limb limb : kLimbs) {
    const LimbJoints j = limb_joints(limb);
    std::printf("  %-9s %s -> %s -> %s, bones %.3f m + %.3f m\n", std::string(limb_name(limb)).c_str(),
                std::string(joint_name(j.root)).c_str(), std::string(joint_name(j.mid)).c_str(),
                std::string(joint_name(j.end)).c_str(), skeleton.bone_length(j.mid), skeleton.bone_length(j.end));
  }
  std::printf("\nanalytic IK (goals in bind model space):\n");
  struct Goal { Limb limb; glm::vec3 p; const char* what; };
  const Goal goals[] = {
      {Limb::left_arm, {0.30f, 1.55f, 0.35f}, "left hand up to the lion head"},
      {Limb::right_arm, {-0.30f, 1.55f, 0.35f}, "right hand up to the lion head"},
      {Limb::left_leg, {0.10f, 0.45f, 0.30f}, "left knee lifted"},
      {Limb::right_leg, {-0.10f, 0.077f, 1.20f}, "right foot out of reach"},
  };
  for (const Goal& g : goals) {
    std::vector<Transform> pose = bind_pose(skeleton);
    IkResult result;
    const LimbJoints j = limb_joints(g.limb);
    LimbIkJob job;
    job.skeleton = &skeleton;
    job.limb = g.limb;
    job.parent_model = skeleton.bind_model()[static_cast<size_t>(j.parent)];
    job.goal_position = g.p;
    job.goal_rotation = glm::identity<glm::quat>();
    job.pose = pose;
    job.result = &result;
    job.run();
    std::printf("  %-9s goal (%5.2f %5.2f %5.2f) %-31s -> %s, effector (%5.2f %5.2f %5.2f), shortfall %.3f m\n",
                std::string(limb_name(g.limb)).c_str(), g.p.x, g.p.y, g.p.z, g.what,
                result.reached ? "reached" : "short", result.effector.x, result.effector.y, result.effector.z,
                result.shortfall);
  }
  std::printf("\nBezier easing (value at u = 0, .25, .5, .75, 1):\n");
  struct Named { const char* name; Ease e; };
  for (const Named& n : {Named{"linear", Ease::linear()}, Named{"ease-in", Ease::ease_in()},
                         Named{"ease-out", Ease::ease_out()}, Named{"ease-in-out", Ease::ease_in_out()},
                         Named{"steep 1,1", Ease::handles(1.0f, 1.0f)}}) {
    std::printf("  %-12s", n.name);
    for (float u : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) std::printf(" %.4f", ease(n.e, u));
    std::printf("\n");
  }
}

int run_demo() {
  print_tour();
  return kExitOk;
}

const bool registered = register_command({"demo", "The built-in demo performance: write, render or edit it",
    [](CLI::App& sub) {
      auto display = std::make_shared<bool>(false);
      auto out = std::make_shared<std::string>();
      sub.add_flag("--display", *display, "Open the editor on the demo (needs a display)");
      sub.add_option("--out", *out, "Render the demo headless into this folder");
      return [=] { return run_demo(); };
    }, 10});

}  // namespace
}  // namespace meihua::app
