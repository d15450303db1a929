// meihua editor: what the 3D viewport shows for the editor's state (no ImGui, no Vulkan):
// the pose at the playhead, the poles, every jump's arc and the selected key's effector.
#pragma once

#include "core/sampler.h"
#include "render/scene.h"
#include "ui/editor_model.h"

namespace meihua::ui {

// Arc colours (sRGB): the selected jump, another jump, an unreachable one.
constexpr glm::u8vec4 kArcSelected{255, 214, 64, 255};
constexpr glm::u8vec4 kArcOther{230, 140, 60, 200};
constexpr glm::u8vec4 kArcUnreachable{235, 60, 50, 255};

// The flight of jump `jump` as the pelvis track moves through it: points from takeoff to
// landing, world space (empty when the span has no time).
std::vector<glm::vec3> jump_arc(const EditorModel& model, size_t jump, int segments = 32);

// World position of a key's effector: pelvis and feet keys are world positions; hand
// keys are in the pelvis heading frame at the key's time; swivel keys mark the limb's
// middle joint in `pose` (nullopt without a pose).
std::optional<glm::vec3> key_effector(const EditorModel& model, const KeyRef& key, const PoseSample* pose);

struct SceneFrameJob {
  const EditorModel* model = nullptr;      // required
  const Skeleton* skeleton = nullptr;      // required
  render::OrbitCamera camera;
  render::SceneFrame* output = nullptr;    // required, caller-owned
  PoseSample* pose = nullptr;              // optional: receives the sampled pose

  bool validate() const { return model && skeleton && output; }
  // Samples the pose at model->view.playhead and fills the frame. False when invalid.
  bool run() const;
};

}  // namespace meihua::ui
