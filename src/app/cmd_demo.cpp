// `meihua demo [--write FILE [--min-keys N]] [--out DIR [--video OUT.mp4]] [--tour]`: the
// built-in demo performance. --write saves it as a performance file; --out renders it
// headless. With neither, prints a short tour of the rig, IK and easing. (`meihua edit`
// with no file opens the editor on it.) --min-keys N lengthens the routine before writing:
// after the demo's last item the performer keeps going on its last poles - stance changes
// and lion-head gestures, in turn - until the generated timeline has at least N keys (a
// long routine for load tests: `meihua edit --bench-frames` on a thousand keys).
#include "app/command.h"
#include "app/render_command.h"
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/anim/easing.h"
#include "core/anim/ik.h"
#include "core/io/performance_io.h"
#include "core/anim/rig.h"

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

struct DemoArgs {
  std::string write;
  int min_keys = 0;
  std::string out;
  std::string video;
  bool tour = false;
};

// Appends in-place items (no pole changes) to the routine and regenerates until the
// timeline has at least `min_keys` keys (at most kMaxMinKeys: the option's range).
constexpr int kMaxMinKeys = 200000;
void lengthen(Performance& demo, size_t min_keys) {
  if (auto error = lengthen_demo(demo, min_keys)) throw CommandError(kExitFailure, "demo: " + error->message);
}

int run_demo(const DemoArgs& args) {
  if (args.write.empty() && args.out.empty()) {
    print_tour();
    return kExitOk;
  }
  if (!args.write.empty()) {
    Performance demo = make_demo_performance();
    if (args.min_keys > 0) lengthen(demo, static_cast<size_t>(args.min_keys));
    if (auto error = save_performance(demo, args.write)) throw CommandError(kExitFailure, error->message);
    std::printf("wrote the demo performance (%zu poles, %zu routine items, %zu keys, %.1f s) to %s\n",
                demo.poles.size(), demo.routine.size(), demo.timeline.key_count(), demo.timeline.duration(),
                args.write.c_str());
  }
  if (args.tour) print_tour();
  if (!args.out.empty()) {
    RenderOptions options;
    options.out_dir = args.out;
    options.video = args.video;
    RenderStats stats;
    const int code = render_to_directory(options, &stats);
    if (code != kExitOk) return code;
    std::printf("rendered %d frames of the demo on %s in %.1f s to %s%s%s\n", stats.frames, stats.device.c_str(),
                stats.seconds, args.out.c_str(), args.video.empty() ? "" : ", video ", args.video.c_str());
  }
  return kExitOk;
}

const bool registered = register_command({"demo", "The built-in demo performance: write, render or edit it",
    [](CLI::App& sub) {
      auto args = std::make_shared<DemoArgs>();
      sub.add_option("--write", args->write, "Write the demo performance to this file")
          ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("the file name is empty") : std::string(); },
                                 "FILE"));
      sub.add_option("--min-keys", args->min_keys,
                     "With --write: lengthen the routine (in place: stances and gestures) to at least N keys")
          ->check(CLI::Range(1, kMaxMinKeys));
      sub.add_option("--out", args->out, "Render the demo headless into this folder (frame_00000.png ...)")
          ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("the folder name is empty") : std::string(); },
                                 "DIR"));
      sub.add_option("--video", args->video, "With --out: also encode this .mp4 (needs ffmpeg)")
          ->check(CLI::Validator([](std::string& s) { return s.empty() ? std::string("the file name is empty") : std::string(); },
                                 "FILE"));
      sub.add_flag("--tour", args->tour, "Also print the rig, IK and easing tour");
      return [=] { return run_demo(*args); };
    }, 10});

}  // namespace
}  // namespace meihua::app
