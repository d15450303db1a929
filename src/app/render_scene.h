// meihua app: turns a performance into render::SceneFrames over time (core -> render).
// Shared by `meihua render` and the render benchmark.
#pragma once

#include "core/performance.h"
#include "core/rig.h"
#include "render/scene.h"

#include <string>

namespace meihua::app {

class SceneSource {
 public:
  // The built-in demo performance.
  SceneSource();
  // A loaded performance.
  explicit SceneSource(Performance performance);

  double duration() const { return duration_; }  // seconds
  double fps() const { return performance_.fps; }
  const Performance& performance() const { return performance_; }
  const std::vector<render::ScenePole>& poles() const { return poles_; }

  // The scene at time t (clamped to [0, duration]); the camera frames the stage.
  render::SceneFrame frame(double t, float aspect) const;

 private:
  void init();
  Performance performance_;
  Skeleton skeleton_;
  std::vector<render::ScenePole> poles_;
  std::vector<int> path_;     // pole indices visited in order (preview motion)
  double duration_ = 0.0;
};

}  // namespace meihua::app
