// meihua editor: onion skin and motion trails (no ImGui): ghost poses of the performer at
// the keys either side of the playhead, and the paths of the feet and the lion head over
// a range of time, world space, for the viewport to draw over the 3D image.
#pragma once

#include "core/anim/rig.h"
#include "core/anim/sampler.h"
#include "ui/editor_model.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace meihua::ui {

// A ghost pose: every joint's world position at `time`.
struct GhostPose {
  double time = 0.0;
  std::vector<glm::vec3> joints;  // kJointCount entries
};

// The ghosts at the nearest key (on any track) before and after the playhead: up to
// `count` each side, nearest first, at least `min_gap` seconds from the playhead and from
// each other (keys a frame apart would draw one ghost on top of the body).
std::vector<GhostPose> onion_skin(const EditorModel& model, const Skeleton& skeleton, int count = 1, double min_gap = 0.1);

// The paths of the left foot, the right foot and the lion head over [t0, t1].
struct MotionTrails {
  double t0 = 0.0, t1 = 0.0;
  uint64_t revision = ~uint64_t{0};  // the document revision they were sampled from
  std::vector<glm::vec3> left_foot, right_foot, lion_head;
};
// Samples the trails over [t0, t1] every 1 / samples_per_second (at least 2 samples);
// does nothing when `trails` already holds that range of that revision (the viewport
// calls it every frame).
void update_trails(MotionTrails& trails, const EditorModel& model, const Skeleton& skeleton, double t0, double t1,
                   double samples_per_second = 30.0);

// The range the viewport's trails cover: the preview range when set, else about a second
// either side of the playhead on a half-second grid (clamped to the routine).
std::pair<double, double> trail_range(const EditorModel& model);

}  // namespace meihua::ui
