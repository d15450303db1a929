// `meihua sample [FILE] (--t T | --fps N) [--json]`: the performer's pose at one time or
// at every frame of a performance (the built-in demo without FILE), in world space.
// --json prints {"poles": [...], "frames": [{"t", "joints", "lion_head", "contacts",
// "planted"}, ...]} (indented for one frame, one line for several); joint names as in
// `meihua rig`; rotations are quaternions [x, y, z, w]; numbers rounded to 1e-6.
#include "app/command.h"
#include "app/performance_input.h"
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/anim/sampler.h"

#include <cmath>
#include <cstdio>
#include <optional>

namespace meihua::app {
namespace {

// Ordered, so "t" leads each frame and "poles" comes before "frames".
using Json = nlohmann::ordered_json;

struct SampleOptions {
  std::string file;
  std::optional<double> time;
  std::optional<double> fps;
  bool json = false;
};

// Micrometre / 1e-6 rounding: readable output that still round-trips what matters.
double rounded(float v) { return std::round(static_cast<double>(v) * 1e6) / 1e6 + 0.0; }
Json vec_json(const glm::vec3& v) { return {rounded(v.x), rounded(v.y), rounded(v.z)}; }
Json quat_json(const glm::quat& q) { return {rounded(q.x), rounded(q.y), rounded(q.z), rounded(q.w)}; }
Json pole_json(int id) { return id < 0 ? Json(nullptr) : Json(id); }

Json frame_json(const PoseSample& s) {
  Json joints = Json::array();
  for (int j = 0; j < kJointCount; ++j) {
    const Transform t = from_matrix(s.model[static_cast<size_t>(j)]);
    joints.push_back({{"name", joint_name(j)}, {"position", vec_json(t.translation)}, {"rotation", quat_json(t.rotation)}});
  }
  return {{"t", std::round(s.time * 1e9) / 1e9},
          {"joints", joints},
          {"lion_head", {{"position", vec_json(s.lion_head.translation)}, {"rotation", quat_json(s.lion_head.rotation)}}},
          {"contacts", {{"left", vec_json(s.contacts[0])}, {"right", vec_json(s.contacts[1])}}},
          {"planted", {{"left", pole_json(s.planted[0])}, {"right", pole_json(s.planted[1])}}}};
}

// The performance to sample, or nullopt after printing every located error.
std::optional<Performance> load_or_demo(const std::string& file) {
  std::optional<Performance> p = load_performance_or_demo(file);
  if (p && file.empty() && p->timeline.key_count() == 0) {
    if (auto err = generate_timeline(*p)) throw CommandError(kExitFailure, "sample: the demo does not generate: " + err->message);
  }
  return p;
}

void print_summary_line(const PoseSample& s) {
  const glm::vec3 p = glm::vec3(s.model[joint::pelvis][3]);
  auto planted = [](int id) { return id < 0 ? std::string("-") : "pole " + std::to_string(id); };
  std::string ik = "all limbs reached";
  for (size_t l = 0; l < kLimbs.size(); ++l) {
    if (!s.ik[l].reached) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s short %.3f m", std::string(limb_name(kLimbs[l])).c_str(), s.ik[l].shortfall);
      ik = buf;
      break;
    }
  }
  std::printf("t %8.3f  pelvis (%6.3f, %6.3f, %6.3f) yaw %6.1f  left %-8s right %-8s  lion head (%6.3f, %6.3f, %6.3f)  %s\n",
              s.time, p.x, p.y, p.z, rad_to_deg(std::atan2(s.model[joint::pelvis][2].x, s.model[joint::pelvis][2].z)),
              planted(s.planted[0]).c_str(),
              planted(s.planted[1]).c_str(), s.lion_head.translation.x, s.lion_head.translation.y,
              s.lion_head.translation.z, ik.c_str());
}

// The most frames `sample --fps` prints: a day at 57 fps, about 12 GB of JSON.
constexpr int64_t kMaxSampleFrames = 5000000;

int run_sample(const SampleOptions& o) {
  if (o.time.has_value() == o.fps.has_value()) {
    throw CommandError(kExitUsage, "sample: give exactly one of --t SECONDS (one frame) or --fps N (every frame)");
  }
  if (o.time && !(std::isfinite(*o.time) && std::fabs(*o.time) <= kMaxPerformanceSeconds)) {
    throw CommandError(kExitUsage, "sample: --t must be a finite number of seconds within +-" +
                                       std::to_string(static_cast<int64_t>(kMaxPerformanceSeconds)));
  }
  if (o.fps && !(*o.fps > 0.0 && *o.fps <= 1000.0)) {
    throw CommandError(kExitUsage, "sample: --fps must be in (0, 1000]");
  }
  const std::optional<Performance> loaded = load_or_demo(o.file);
  if (!loaded) return kExitUsage;
  const Performance& perf = *loaded;
  const Skeleton skeleton;
  const double duration = perf.timeline.duration();
  // The frames stream in constant memory, but what they print is bounded too: a day at
  // 1000 fps would be some 180 GB of JSON.
  if (o.fps) {
    const double want = std::floor(duration * *o.fps + 1e-6) + 1.0;
    if (want > static_cast<double>(kMaxSampleFrames)) {
      char text[160];
      std::snprintf(text, sizeof text, "sample: --fps %g gives %.0f frames (about %.0f GB of JSON); at most %lld are printed "
                                       "(lower --fps)",
                    *o.fps, want, want * 2.35e3 / 1e9, static_cast<long long>(kMaxSampleFrames));
      throw CommandError(kExitUsage, text);
    }
  }
  const int64_t frames = o.time ? 1 : frame_count(duration, *o.fps);

  PoseSample pose;
  SamplePoseJob job{&perf, &skeleton, 0.0, true, &pose};
  if (!o.json) {
    std::printf("%s: %zu poles, %zu routine items, %zu keys, %.3f s; %lld frame%s\n",
                o.file.empty() ? "demo" : o.file.c_str(), perf.poles.size(), perf.routine.size(),
                perf.timeline.key_count(), duration, static_cast<long long>(frames), frames == 1 ? "" : "s");
  }
  Json poles = Json::array();
  for (const Pole& p : perf.poles) poles.push_back({{"id", p.id}, {"top", vec_json(p.top())}, {"radius", rounded(p.radius)}});
  if (o.json && frames == 1) {
    job.time = o.time ? *o.time : 0.0;
    if (!job.run()) throw CommandError(kExitFailure, "sample: the pose job refused its input");
    const Json out = {{"poles", poles}, {"frames", Json::array({frame_json(pose)})}};
    std::printf("%s\n", out.dump(2).c_str());  // pretty for one frame
    return kExitOk;
  }
  // Many frames: streamed one at a time, in constant memory, as the one line that
  // dumping {"poles": ..., "frames": [...]} whole would print.
  if (o.json) std::printf("{\"poles\":%s,\"frames\":[", poles.dump().c_str());
  for (int64_t f = 0; f < frames; ++f) {
    job.time = o.time ? *o.time : static_cast<double>(f) / *o.fps;
    if (!job.run()) throw CommandError(kExitFailure, "sample: the pose job refused its input");
    if (o.json) {
      std::printf(f ? ",%s" : "%s", frame_json(pose).dump().c_str());
    } else {
      print_summary_line(pose);
    }
  }
  if (o.json) std::printf("]}\n");
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) throw CommandError(kExitFailure, "sample: cannot write the output");
  return kExitOk;
}

const bool registered = register_command({"sample", "Pose the performer at a time (--t) or every frame (--fps), world space",
    [](CLI::App& sub) {
      auto o = std::make_shared<SampleOptions>();
      sub.add_option("file", o->file, "Performance file (default: the built-in demo)");
      sub.add_option_function<double>("--t", [o](const double& t) { o->time = t; }, "Sample one time, seconds");
      sub.add_option_function<double>("--fps", [o](const double& f) { o->fps = f; },
                                      "Sample every frame from 0 to the last key at N frames per second");
      sub.add_flag("--json", o->json, "Print JSON: poles and frames (joints, lion head, contacts, planted)");
      return [=] { return run_sample(*o); };
    }, 45});

}  // namespace
}  // namespace meihua::app
