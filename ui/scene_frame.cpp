#include "ui/scene_frame.h"

#include "core/anim/sampler.h"

#include <glm/gtc/matrix_transform.hpp>

namespace meihua::ui {

std::vector<glm::vec3> jump_arc(const EditorModel& model, size_t jump, int segments) {
  std::vector<glm::vec3> points;
  if (jump >= model.doc.timeline.jumps.size() || segments < 1) return points;
  const JumpSpan& span = model.doc.timeline.jumps[jump];
  if (!(span.landing > span.takeoff)) return points;
  const auto& pelvis = model.doc.timeline.track(TrackId::pelvis).keys;
  if (pelvis.empty()) return points;
  points.reserve(static_cast<size_t>(segments) + 1);
  for (int i = 0; i <= segments; ++i) {
    const double t = span.takeoff + (span.landing - span.takeoff) * i / segments;
    points.push_back(evaluate_track(pelvis, t, model.doc.g).position);
  }
  return points;
}

std::optional<glm::vec3> key_effector(const EditorModel& model, const KeyRef& key, const PoseSample* pose) {
  const auto& keys = model.doc.timeline.track(key.track).keys;
  if (key.index < 0 || static_cast<size_t>(key.index) >= keys.size()) return std::nullopt;
  const Key& k = keys[static_cast<size_t>(key.index)];
  switch (key.track) {
    case TrackId::pelvis:
    case TrackId::left_foot:
    case TrackId::right_foot:
      return k.position;
    case TrackId::left_hand:
    case TrackId::right_hand: {
      const TrackValue pelvis = evaluate_track(model.doc.timeline.track(TrackId::pelvis).keys, k.time, model.doc.g);
      const glm::mat4 heading = glm::rotate(glm::translate(glm::mat4(1.0f), pelvis.position), pelvis.yaw, glm::vec3(0, 1, 0));
      return glm::vec3(heading * glm::vec4(k.position, 1.0f));
    }
    default: {
      if (!pose) return std::nullopt;
      static constexpr int kMid[4] = {joint::left_elbow, joint::right_elbow, joint::left_knee, joint::right_knee};
      const int limb = static_cast<int>(key.track) - static_cast<int>(TrackId::left_arm_swivel);
      return glm::vec3(pose->model[static_cast<size_t>(kMid[limb])][3]);
    }
  }
}

std::optional<EffectorMarker> effector_marker(const EditorModel& model, const KeyRef& key, const PoseSample* pose) {
  const std::optional<glm::vec3> at = key_effector(model, key, pose);
  if (!at) return std::nullopt;
  EffectorMarker marker;
  marker.at_key = *at;
  const double t = model.view.playhead;
  const auto& keys = model.doc.timeline.track(key.track).keys;
  std::optional<glm::vec3> now;
  switch (key.track) {
    case TrackId::pelvis:
    case TrackId::left_foot:
    case TrackId::right_foot:
      now = evaluate_track(keys, t, model.doc.g).position;
      break;
    case TrackId::left_hand:
    case TrackId::right_hand: {
      const TrackValue hand = evaluate_track(keys, t, model.doc.g);
      const TrackValue pelvis = evaluate_track(model.doc.timeline.track(TrackId::pelvis).keys, t, model.doc.g);
      const glm::mat4 heading = glm::rotate(glm::translate(glm::mat4(1.0f), pelvis.position), pelvis.yaw, glm::vec3(0, 1, 0));
      now = glm::vec3(heading * glm::vec4(hand.position, 1.0f));
      break;
    }
    default:
      break;  // swivel keys mark the limb in the pose at the playhead already
  }
  if (now && glm::length(*now - marker.at_key) > 0.01f) marker.now = now;
  return marker;
}

glm::vec3 pole_label_anchor(const Pole& pole) { return {pole.ground.x, 0.0f, pole.ground.y}; }

bool SceneFrameJob::run() const {
  if (!validate()) return false;
  const EditorModel& m = *model;
  render::SceneFrame& f = *output;
  PoseSample local_pose;
  PoseSample& p = pose ? *pose : local_pose;
  const bool sampled = sample_pose(m.doc, *skeleton, m.view.playhead, p);
  f.joint_model.clear();
  if (sampled) {
    f.joint_model.assign(p.model.begin(), p.model.end());
    f.lion_head = p.lion_head.matrix();
  }
  f.show_lion_head = true;
  f.poles.clear();
  for (const Pole& pole : m.doc.poles) f.poles.push_back({pole.id, pole.ground.x, pole.ground.y, pole.height, pole.radius});
  f.arcs.clear();
  for (size_t j = 0; j < m.doc.timeline.jumps.size(); ++j) {
    render::SceneArc arc;
    arc.points = jump_arc(m, j);
    const bool reachable = j < m.jumps.size() && m.jumps[j].reachable;
    arc.color = !reachable ? kArcUnreachable : static_cast<int>(j) == m.selection.jump ? kArcSelected : kArcOther;
    if (arc.points.size() >= 2) f.arcs.push_back(std::move(arc));
  }
  if (route_preview && route_preview->size() >= 2) f.arcs.push_back({*route_preview, kRoutePreview});
  f.highlight.reset();
  if (m.selection.active) f.highlight = key_effector(m, *m.selection.active, sampled ? &p : nullptr);
  f.camera = camera;
  f.time = static_cast<float>(m.view.playhead);
  return true;
}

}  // namespace meihua::ui
