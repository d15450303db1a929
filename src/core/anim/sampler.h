// meihua core: the performer's pose at any time of a performance (docs/design.md §5.6).
//
// One job turns the nine tracks at time t into a full pose: the pelvis key places the
// root, each foot key is a sole point on the floor or a pole top, each hand key a palm
// centre in the pelvis heading frame; the four limbs are solved with the analytic IK
// (LimbIkJob), then forward kinematics gives every joint in world space, the lion head
// follows the hands, and the feet report their contacts.
//
// Spaces: `local` is relative to each joint's parent (the pelvis's local transform is
// its world placement), `model` is world space. Units: metres, seconds, radians.
// Sampling allocates nothing; keys are found by binary search (cost grows with log n),
// after trying the segments the output holds from its previous sample (playback: O(1)).
#pragma once

#include "core/anim/ik.h"
#include "core/performance.h"
#include "core/anim/rig.h"

#include <array>

namespace meihua {

// What a track yields where it has no keys (documented defaults, never NaN):
//   pelvis: standing at the skeleton's bind pelvis height above the origin, start_yaw;
//   feet:   their bind offset from the pelvis (in the heading frame), yaw = the pelvis's;
//   hands:  default_palm_position(); swivel: 0.
// Palm centre of a hand holding the lion head in front of the chest, in the pelvis
// heading frame (+X left, +Y up, +Z forward), metres; scales with the skeleton height.
glm::vec3 default_palm_position(const Skeleton& skeleton, Side side);

// The orientation (model space) of a wrist whose palm, at `palm`, grips the lion head's
// crossbar overhand: fingers between the heading and the reach from the shoulder, palm
// facing down and slightly toward the other hand. `heading` is the pelvis heading
// rotation (about +Y); `shoulder` the shoulder joint, world.
glm::quat grip_rotation(Side side, const glm::quat& heading, const glm::vec3& shoulder, const glm::vec3& palm);

struct PoseSample {
  double time = 0.0;                            // seconds, the time sampled
  std::array<Transform, kJointCount> local{};   // per joint, local to its parent
  std::array<glm::mat4, kJointCount> model{};   // per joint, world space
  Transform lion_head;                          // the prop's frame, world (lion_head_frame)
  std::array<glm::vec3, 2> contacts{};          // sole point of each solved foot, world,
                                                // indexed by Side (left, right)
  std::array<int, 2> planted{-1, -1};           // pole id a foot rests on, -1 = none
                                                // (see SamplePoseJob), indexed by Side
  std::array<IkResult, 4> ik{};                 // per limb, indexed as kLimbs
  std::array<TrackValue, kTrackCount> tracks{}; // each track's value at `time`
};

// Sample one time of a performance.
//
// A foot is *planted* on pole p when its track is resting at t — t lies in a hold
// segment, before the first or after the last key, or between two keys that both name
// pole p at the same position — and that rest position is on p's top disc (within
// 1 mm of its height and inside its radius). The solved sole point of a planted foot
// lies on the pole top whenever the IK goal is reachable.
//
// Limb goals: legs — the ankle at the sole point minus the yaw-turned sole offset, the
// foot flat and turned to its yaw, the knee pointing between the toes and the hips;
// arms — the wrist at the palm minus the grip offset, oriented by grip_rotation(), the
// elbow down and out (the IK default). The swivel tracks add to each limb's swivel.
// With apply_limits the hip, knee, shoulder and elbow keep limits_for()'s ranges; the
// wrist and ankle do not (their orientation is prescribed, and meeting their limits by
// swinging the knee or elbow elsewhere makes the swivel jump between frames).
struct SamplePoseJob {
  const Performance* performance = nullptr;  // required; its timeline's keys are sampled
  const Skeleton* skeleton = nullptr;        // required
  double time = 0.0;                         // seconds; before the first key / after the
                                             // last, each track holds its end value
  bool apply_limits = true;                  // joint limits in the limb IK
  PoseSample* output = nullptr;              // required, caller-owned

  // False when a required pointer is missing or time is not finite.
  bool validate() const;
  // False (output untouched) when validate() fails; otherwise fills *output.
  bool run() const;
};

// SamplePoseJob in one call: the pose at `time`, with joint limits, into `output`.
inline bool sample_pose(const Performance& performance, const Skeleton& skeleton, double time, PoseSample& output) {
  return SamplePoseJob{&performance, &skeleton, time, true, &output}.run();
}

// Number of frames that sample [0, duration] at `fps`: frame i is at i / fps, the last
// one at or before `duration` (at least 1). 0 when fps is not > 0, duration < 0 or the
// count would pass 1e9.
int frame_count(double duration, double fps);

// A synthetic performance for benchmarks and seek tests: on four poles (two 1.2 m, two
// 1.3 m, 0.45 m ahead), the feet take turns stepping forward and back every 0.5 s, the
// pelvis stays over the feet, the hands raise and lower the lion head and the swivels
// sway. Every track has `keys_per_track` keys (>= 1), 0.5 s apart.
Performance make_stepping_performance(int keys_per_track);

}  // namespace meihua
