// meihua editor: what the 3D viewport shows for the editor's state (no ImGui, no Vulkan):
// the pose at the playhead, the poles, every jump's arc and the selected key's effector.
#pragma once

#include "core/anim/sampler.h"
#include "render/scene.h"
#include "ui/editor_model.h"

namespace meihua::ui {

// Arc colours (sRGB): the selected jump, another jump, an unreachable one.
constexpr glm::u8vec4 kArcSelected{255, 214, 64, 255};
constexpr glm::u8vec4 kArcOther{230, 140, 60, 200};
constexpr glm::u8vec4 kArcUnreachable{235, 60, 50, 255};
// A planned route on show (not yet accepted): its path over the pole tops.
constexpr glm::u8vec4 kRoutePreview{90, 230, 255, 255};

// The flight of jump `jump` as the pelvis track moves through it: points from takeoff to
// landing, world space (empty when the span has no time).
std::vector<glm::vec3> jump_arc(const EditorModel& model, size_t jump, int segments = 32);

// World position of a key's effector: pelvis and feet keys are world positions; hand
// keys are in the pelvis heading frame at the key's time; swivel keys mark the limb's
// middle joint in `pose` (nullopt without a pose).
std::optional<glm::vec3> key_effector(const EditorModel& model, const KeyRef& key, const PoseSample* pose);

// The selected key's marker in the viewport: the effector where the key puts it, and
// (when the playhead is elsewhere and the effector is not there now) where it is at the
// playhead, so the overlay can draw a line between them and say which is which.
struct EffectorMarker {
  glm::vec3 at_key{0.0f};
  std::optional<glm::vec3> now;  // set when it is more than 1 cm from at_key
};
std::optional<EffectorMarker> effector_marker(const EditorModel& model, const KeyRef& key, const PoseSample* pose);

// Where a pole's id label goes: at the pole's foot on the floor, not at its top, where
// the performer's legs stand.
glm::vec3 pole_label_anchor(const Pole& pole);

struct SceneFrameJob {
  const EditorModel* model = nullptr;      // required
  const Skeleton* skeleton = nullptr;      // required
  render::OrbitCamera camera;
  render::SceneFrame* output = nullptr;    // required, caller-owned
  PoseSample* pose = nullptr;              // optional: receives the sampled pose
  const std::vector<glm::vec3>* route_preview = nullptr;  // optional: a planned route's path

  bool validate() const { return model && skeleton && output; }
  // Samples the pose at model->view.playhead and fills the frame. False when invalid.
  bool run() const;
};

}  // namespace meihua::ui
