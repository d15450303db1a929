// meihua core: the performer's skeleton, its bind pose, forward kinematics and the
// lion-head prop (docs/design.md §1).
//
// Spaces: a joint's *local* transform is relative to its parent; *model* space is the
// skeleton's own space (the root joint's parent space). When the performer is animated
// the pelvis local transform is its placement in the world, so model space of an
// animated pose is world space. Units: metres, radians. Bind pose: a T-pose facing +Z,
// feet on y = 0, left side on +X, every bind local rotation the identity (so each
// joint's frame is aligned with the model axes in the bind pose).
#pragma once

#include "core/anim/transform.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace meihua {

// Joint indices of the performer skeleton. Parents always come before children.
namespace joint {
enum Index : int16_t {
  pelvis, spine, chest, neck, head,
  left_clavicle, left_shoulder, left_elbow, left_wrist,
  right_clavicle, right_shoulder, right_elbow, right_wrist,
  left_hip, left_knee, left_ankle, left_toe,
  right_hip, right_knee, right_ankle, right_toe,
  kCount
};
}  // namespace joint
constexpr int kJointCount = joint::kCount;

// snake_case joint names, the same everywhere the tool prints them.
std::string_view joint_name(int joint_index);

enum class Side : uint8_t { left, right };
enum class Limb : uint8_t { left_arm, right_arm, left_leg, right_leg };
constexpr std::array<Limb, 4> kLimbs{Limb::left_arm, Limb::right_arm, Limb::left_leg, Limb::right_leg};

// The joints of a 7-DOF limb chain: root (shoulder/hip, 3 DOF), mid (elbow/knee, 1 DOF),
// end (wrist/ankle, 3 DOF), and the root's parent (clavicle/pelvis).
struct LimbJoints {
  int16_t parent, root, mid, end;
};
// Inline: the sampler and the limb IK ask these several times per limb per frame.
constexpr LimbJoints limb_joints(Limb limb) {
  switch (limb) {
    case Limb::left_arm: return {joint::left_clavicle, joint::left_shoulder, joint::left_elbow, joint::left_wrist};
    case Limb::right_arm: return {joint::right_clavicle, joint::right_shoulder, joint::right_elbow, joint::right_wrist};
    case Limb::left_leg: return {joint::pelvis, joint::left_hip, joint::left_knee, joint::left_ankle};
    case Limb::right_leg: return {joint::pelvis, joint::right_hip, joint::right_knee, joint::right_ankle};
  }
  return {};
}
constexpr bool is_leg(Limb limb) { return limb == Limb::left_leg || limb == Limb::right_leg; }
constexpr Side limb_side(Limb limb) {
  return (limb == Limb::left_arm || limb == Limb::left_leg) ? Side::left : Side::right;
}
// "left-arm", "right-arm", "left-leg", "right-leg".
std::string_view limb_name(Limb limb);
std::optional<Limb> parse_limb(std::string_view name);

// Body proportions. Every length is derived from `height` with standard anthropometric
// ratios, so one number sets the whole skeleton.
struct Proportions {
  float height = 1.70f;  // metres, floor to crown, > 0
};

class Skeleton {
 public:
  explicit Skeleton(const Proportions& proportions = {});

  static constexpr size_t size() { return kJointCount; }
  const Proportions& proportions() const { return proportions_; }

  // Parent index per joint, -1 for the root.
  std::span<const int16_t> parents() const { return parents_; }
  // Bind pose, local to each parent.
  std::span<const Transform> bind_local() const { return bind_local_; }
  // Bind pose in model space and its inverse (the skinning inverse-bind matrices).
  std::span<const glm::mat4> bind_model() const { return bind_model_; }
  std::span<const glm::mat4> inverse_bind_model() const { return inverse_bind_model_; }
  glm::vec3 bind_position(int joint_index) const { return glm::vec3(bind_model_[joint_index][3]); }

  // Index of a joint by its snake_case name, or -1.
  static int find(std::string_view name);
  // Bind distance from a joint to its parent (0 for the root), metres.
  float bone_length(int joint_index) const;

  // Point on the sole under the ankle, in the ankle's local frame: the contact point
  // that stands on a pole top.
  glm::vec3 sole_offset() const { return sole_offset_; }
  // Palm centre in the wrist's local frame (where the lion head is gripped).
  glm::vec3 grip_offset(Side side) const;
  // Height of the pelvis above the floor in the bind pose, metres.
  float pelvis_height() const { return bind_position(joint::pelvis).y; }

 private:
  Proportions proportions_;
  std::array<int16_t, kJointCount> parents_{};
  std::array<Transform, kJointCount> bind_local_{};
  std::array<glm::mat4, kJointCount> bind_model_{};
  std::array<glm::mat4, kJointCount> inverse_bind_model_{};
  glm::vec3 sole_offset_{0.0f};
  float grip_length_ = 0.0f;
};

// Forward kinematics: local transforms to model-space matrices.
struct LocalToModelJob {
  std::span<const int16_t> parents;   // per joint, parents before children
  std::span<const Transform> local;   // per joint, local to parent
  glm::mat4 root{1.0f};               // parent of the root joints (model to world)
  std::span<glm::mat4> model;         // output, caller-owned, size >= local.size()

  bool validate() const;
  // False (and nothing written) when validate() fails.
  bool run() const;
};

// The lion-head prop's frame, from the hands and the chest (docs/design.md §1, ours): origin
// midway between the two palms; +X along right palm -> left palm, +Z the chest's
// forward (+Z) made perpendicular to +X, +Y = Z x X. All matrices in the same space.
Transform lion_head_frame(const Skeleton& skeleton, const glm::mat4& left_wrist,
                          const glm::mat4& right_wrist, const glm::mat4& chest);

// Convenience: the bind pose's local transforms as a vector (a pose to edit).
std::vector<Transform> bind_pose(const Skeleton& skeleton);

}  // namespace meihua
