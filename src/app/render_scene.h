// meihua app: turns a performance into render::SceneFrames over time (core -> render):
// the sampler's pose (joints, lion head), the poles, and the arc of the jump in progress
// or coming next. Shared by `meihua render` and the render benchmark.
#pragma once

#include "core/performance.h"
#include "core/rig.h"
#include "render/scene.h"

#include <vector>

namespace meihua::app {

class SceneSource {
 public:
  // The built-in demo performance (core/demo_performance.h).
  SceneSource();
  // A loaded performance.
  explicit SceneSource(Performance performance);

  double duration() const { return duration_; }  // seconds, >= 0
  double fps() const { return performance_.fps; }
  const Performance& performance() const { return performance_; }
  const std::vector<render::ScenePole>& poles() const { return poles_; }

  // The scene at time t (clamped to [0, duration]) with a camera framing the stage for
  // this aspect ratio and leaning toward the performer.
  render::SceneFrame frame(double t, float aspect) const;

 private:
  void init();
  Performance performance_;
  Skeleton skeleton_;
  std::vector<render::ScenePole> poles_;
  std::vector<std::vector<glm::vec3>> arcs_;  // per timeline jump: the pelvis in flight
  double duration_ = 0.0;
};

}  // namespace meihua::app
