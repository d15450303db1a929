// meihua render: turns a performance into SceneFrames over time (core -> render): the
// sampler's pose (joints, lion head), the poles, and the arc of the jump in progress or
// coming next. Used by `meihua render`, the render benchmark and the golden-image tests.
#pragma once

#include "core/performance.h"
#include "core/anim/rig.h"
#include "render/scene.h"

#include <vector>

namespace meihua::render {

class PerformanceScene {
 public:
  // The built-in demo performance (core/choreography/demo_performance.h).
  PerformanceScene();
  // A loaded performance.
  explicit PerformanceScene(Performance performance);

  double duration() const { return duration_; }  // seconds, >= 0
  double fps() const { return performance_.fps; }
  const Performance& performance() const { return performance_; }
  const std::vector<ScenePole>& poles() const { return poles_; }

  // The scene at time t (clamped to [0, duration]) with a camera framing the stage for
  // this aspect ratio and leaning toward the performer.
  SceneFrame frame(double t, float aspect) const;

  // `from` turned to frame the performer's pose at time t (clamped; frame_performer()).
  OrbitCamera framed_performer(double t, const OrbitCamera& from, float aspect) const;
  // The follow camera at time t (follow_camera_at() over framed_performer()): a function
  // of t alone, so every frame of a render split into ranges is the frame a whole render
  // draws.
  OrbitCamera follow_camera(double t, const OrbitCamera& from, float aspect, const FollowWindow& window = {}) const;

 private:
  void init();
  Performance performance_;
  Skeleton skeleton_;
  std::vector<ScenePole> poles_;
  std::vector<std::vector<glm::vec3>> arcs_;  // per timeline jump: the pelvis in flight
  double duration_ = 0.0;
};

}  // namespace meihua::render
