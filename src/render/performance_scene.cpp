#include "render/performance_scene.h"

#include "core/choreography/demo_performance.h"
#include "core/anim/sampler.h"

#include <algorithm>
#include <cmath>

namespace meihua::render {

PerformanceScene::PerformanceScene() : performance_(make_demo_performance()) { init(); }
PerformanceScene::PerformanceScene(Performance performance) : performance_(std::move(performance)) { init(); }

void PerformanceScene::init() {
  poles_.clear();
  for (const Pole& p : performance_.poles) poles_.push_back({p.id, p.ground.x, p.ground.y, p.height, p.radius});
  duration_ = std::max(0.0, performance_.timeline.duration());
  arcs_.clear();
  const auto& pelvis = performance_.timeline.track(TrackId::pelvis).keys;
  for (const JumpSpan& jump : performance_.timeline.jumps) {
    std::vector<glm::vec3> arc;
    const int n = 32;
    for (int i = 0; i <= n && jump.landing > jump.takeoff; ++i) {
      const double t = jump.takeoff + (jump.landing - jump.takeoff) * i / n;
      arc.push_back(evaluate_track(pelvis, t, performance_.g).position);
    }
    arcs_.push_back(std::move(arc));
  }
}

SceneFrame PerformanceScene::frame(double t, float aspect) const {
  t = std::clamp(t, 0.0, duration_);
  SceneFrame f;
  f.poles = poles_;
  f.time = static_cast<float>(t);

  PoseSample pose;
  if (sample_pose(performance_, skeleton_, t, pose)) {
    f.joint_model.assign(pose.model.begin(), pose.model.end());
    f.lion_head = pose.lion_head.matrix();
  }

  // The jump in progress, or the next one within two seconds.
  const auto& jumps = performance_.timeline.jumps;
  for (size_t j = 0; j < jumps.size(); ++j) {
    if (t <= jumps[j].recover_end && t >= jumps[j].anticipate_start - 2.0 && arcs_[j].size() >= 2) {
      f.arcs.push_back({arcs_[j], glm::u8vec4(255, 200, 60, 255)});
      break;
    }
  }

  // Frame the stage, leaning a third of the way toward the performer.
  f.camera = frame_stage(poles_, aspect);
  if (!f.joint_model.empty()) {
    const glm::vec3 pelvis(f.joint_model[0][3]);
    f.camera.target = glm::mix(f.camera.target, pelvis, 0.35f);
  }
  return f;
}

OrbitCamera PerformanceScene::framed_performer(double t, const OrbitCamera& from, float aspect) const {
  PoseSample pose;
  if (!sample_pose(performance_, skeleton_, std::clamp(t, 0.0, duration_), pose)) return from;
  return frame_performer(pose.model, pose.lion_head.matrix(), from, aspect);
}

OrbitCamera PerformanceScene::follow_camera(double t, const OrbitCamera& from, float aspect,
                                            const FollowWindow& window) const {
  return follow_camera_at(from, t, [&](double s) { return framed_performer(s, from, aspect); }, window);
}

}  // namespace meihua::render
