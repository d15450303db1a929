// meihua core: closed-form 7-DOF limb IK (docs/design.md §5, after Tolani, Goswami
// & Badler 2000, "IKAN"). Never iterative.
//
//   M_goal = R_root · T_root · R_mid · T_mid · R_end
//
// Spaces: every input and output position/rotation is in *model* space of the current
// pose unless said otherwise; the solved rotations are written as *local* rotations
// (relative to each joint's parent) into the caller's pose. Units: metres, radians.
#pragma once

#include "core/anim/rig.h"

#include <optional>
#include <span>

namespace meihua {

// Joint limits of one limb. Angles are radians, measured from the bind pose in the
// parent's frame. Defaults (limits_for()) are human ranges for a lion dancer.
struct JointLimits {
  float swivel_min = -kPi;   // allowed swivel angle phi, relative to the pole direction
  float swivel_max = kPi;
  float mid_flex_max = deg_to_rad(150.0f);  // elbow/knee flexion from straight
  // Root (shoulder/hip) and end (wrist/ankle) as swing-twist bounds relative to bind:
  float root_swing_max = deg_to_rad(170.0f);  // angle of the bone direction from bind
  float root_twist_min = -deg_to_rad(90.0f), root_twist_max = deg_to_rad(90.0f);
  float end_swing_max = deg_to_rad(80.0f);
  float end_twist_min = -deg_to_rad(80.0f), end_twist_max = deg_to_rad(80.0f);
};
JointLimits limits_for(Limb limb);
// Right-side limits are the mirror image of the left: twist bounds negated and swapped.
// Twist is the swing-twist twist about the bind bone axis (root: T1 = mid's bind offset; end: the same axis, bind limbs are straight).

// Elbow/knee hinge axis in the mid joint's (bind) frame: +Z left arm, -Z right arm, +X legs, so flexion > 0 folds the shin backward and the forearm up from the T-pose.
glm::vec3 limb_hinge_axis(Limb limb);
// Default pole (parent space) for a unit root->end axis: legs cross(axis, +X) + 0.1 +Z (knee forward, smooth as the leg swings), arms (±0.3, -1, -0.5) (down, slightly out and back).
glm::vec3 default_pole(Limb limb, const glm::vec3& axis);

struct IkResult {
  bool reached = false;   // FK of the solution meets the goal position (within 1e-5 m)
  float shortfall = 0.0f; // metres the goal lies outside the reachable shell, 0 if reached
  bool limited = false;   // no swivel kept every angle inside its limits (least violation used)
  float swivel = 0.0f;    // the swivel angle phi actually used, radians from the pole
  glm::vec3 effector{0.0f};  // model-space end-joint position of the solution
};

// Solve one limb. Writes the local rotations of the limb's root, mid and end joints into
// `pose` (translations are left as they are: bones never stretch).
// The bind pose's mid/end offsets must be collinear (straight limbs; validate() checks),
// bind rotations identity, and pose's mid/end translations the bind ones.
// With limits, mid_flex_max also shrinks the reach (shortfall counts from that shell), the
// swivel is the feasible one nearest the request, else the one of least total excess
// (radians) with result.limited set; the goal position is met either way when reachable.
struct LimbIkJob {
  const Skeleton* skeleton = nullptr;  // required
  Limb limb = Limb::left_arm;
  glm::mat4 parent_model{1.0f};        // model matrix of limb_joints(limb).parent in this pose
                                       // (rigid: orthonormal within 1e-3, no mirror)
  glm::vec3 goal_position{0.0f};       // model space, where the end joint (wrist/ankle) goes
  glm::quat goal_rotation = glm::identity<glm::quat>();  // model space, end joint orientation
  std::optional<glm::vec3> pole;       // model-space direction the mid joint should point to;
                                       // default: knees forward, elbows down and slightly out
  float swivel = 0.0f;                 // requested phi, radians, added around the root->end axis
                                       // (positive swings the mid joint outward on either side)
  bool apply_limits = true;
  const JointLimits* limits = nullptr; // nullptr: limits_for(limb)
  std::span<Transform> pose;           // in/out: local transforms, size kJointCount
  IkResult* result = nullptr;          // optional output

  bool validate() const;
  // False (and nothing written) when validate() fails: no skeleton, pose too small,
  // or a non-finite input.
  bool run() const;
};

}  // namespace meihua
