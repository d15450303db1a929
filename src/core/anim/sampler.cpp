#include "core/anim/sampler.h"

#include <algorithm>
#include <cmath>
#include <optional>

namespace meihua {
namespace {

constexpr float kPlantedHeightTolerance = 1e-3f;  // metres

glm::quat yaw_rotation(float yaw) { return glm::angleAxis(yaw, glm::vec3(0.0f, 1.0f, 0.0f)); }

const Track& track_of(const Performance& p, TrackId id) { return p.timeline.track(id); }

// The pole a foot track rests on at its segment `seg` (see SamplePoseJob), or -1.
int resting_pole(std::span<const Key> keys, int seg) {
  if (keys.empty()) return -1;
  if (seg < 0) return keys.front().pole;
  const size_t i = static_cast<size_t>(seg);
  const Key& a = keys[i];
  if (i + 1 >= keys.size() || a.interp == Interp::hold) return a.pole;
  const Key& b = keys[i + 1];
  if (a.pole >= 0 && b.pole == a.pole && a.position == b.position) return a.pole;
  return -1;
}

bool on_pole_top(const Pole& pole, const glm::vec3& sole) {
  if (std::fabs(sole.y - pole.height) > kPlantedHeightTolerance) return false;
  const glm::vec2 d = glm::vec2(sole.x, sole.z) - pole.ground;
  return glm::dot(d, d) <= pole.radius * pole.radius;
}

// The limb limits the sampler solves with: the human ranges of limits_for(), except
// the wrist and ankle. Their orientation is prescribed (a flat foot, the grip), so their
// limits can only be met by swinging the knee or elbow elsewhere; the nearest such
// swivel can jump from one side to the other between frames. The end joint takes what
// the goal asks; the hip, shoulder, knee and elbow keep their ranges.
const std::array<JointLimits, 4>& sampling_limits() {
  static const std::array<JointLimits, 4> limits = [] {
    std::array<JointLimits, 4> l;
    for (size_t i = 0; i < kLimbs.size(); ++i) {
      l[i] = limits_for(kLimbs[i]);
      l[i].end_swing_max = kPi;
      l[i].end_twist_min = -kPi;
      l[i].end_twist_max = kPi;
    }
    return l;
  }();
  return limits;
}

// Forward kinematics in two passes: the chain from the pelvis to both clavicles (the
// arms' IK parents) before the limb solves, every other joint after them. Each list
// keeps parents before children.
constexpr int kChain[] = {joint::pelvis, joint::spine, joint::chest, joint::left_clavicle, joint::right_clavicle};
constexpr int kBelowChain[] = {joint::neck,       joint::head,        joint::left_shoulder,  joint::left_elbow,
                               joint::left_wrist, joint::right_shoulder, joint::right_elbow, joint::right_wrist,
                               joint::left_hip,   joint::left_knee,   joint::left_ankle,     joint::left_toe,
                               joint::right_hip,  joint::right_knee,  joint::right_ankle,    joint::right_toe};
static_assert(std::size(kChain) + std::size(kBelowChain) == kJointCount);

// The model matrices of `joints` (parents before children, the parents' placed) from
// their local transforms.
void place(PoseSample& out, std::span<const int16_t> parents, std::span<const int> joints) {
  for (int j : joints) {
    const int p = parents[static_cast<size_t>(j)];
    const Transform& local = out.local[static_cast<size_t>(j)];
    glm::mat4& m = out.model[static_cast<size_t>(j)];
    if (p < 0) {
      m = local.matrix();
    } else if (local.rotation == glm::identity<glm::quat>()) {
      // Half the joints keep their bind rotation, the identity: the parent's axes carry
      // over as they are (child_model would multiply them by the identity's ones and zeros;
      // the same values, but for the sign of a zero in the last row, now the parent's).
      const glm::mat4& parent = out.model[static_cast<size_t>(p)];
      const glm::vec3& t = local.translation;
      m = parent;
      m[3] = parent[0] * t.x + parent[1] * t.y + parent[2] * t.z + parent[3];
    } else {
      m = child_model(out.model[static_cast<size_t>(p)], local);
    }
  }
}

}  // namespace

glm::vec3 default_palm_position(const Skeleton& skeleton, Side side) {
  const float s = skeleton.proportions().height / 1.70f;
  return glm::vec3(side == Side::left ? 0.20f : -0.20f, 0.30f, 0.38f) * s;
}

glm::quat grip_rotation(Side side, const glm::quat& heading, const glm::vec3& shoulder, const glm::vec3& palm) {
  const glm::vec3 forward = rotate_z(heading, 1.0f);  // heading * +Z
  const glm::vec3 left = rotate_x(heading, 1.0f);     // heading * +X
  // Fingers between the heading and the reach, so the wrist bends little however far
  // out the hand swings; an overhand grip on the head's crossbar, the palm facing down
  // and a little toward the other hand. (Palms facing each other put the wrist near its
  // twist limit for most elbow swivels; this grip keeps swivel 0 well inside them.)
  glm::vec3 reach = palm - shoulder;
  const float reach_len = glm::length(reach);
  reach = reach_len > 1e-4f ? reach / reach_len : forward;
  glm::vec3 fingers = forward + 0.5f * reach;
  const float fl = glm::length(fingers);
  fingers = fl > 1e-4f ? fingers / fl : forward;
  const glm::vec3 inward = side == Side::left ? -left : left;
  const glm::vec3 facing = glm::vec3(0.0f, -1.0f, 0.0f) + 0.25f * inward;
  glm::vec3 palm_normal = facing - fingers * glm::dot(fingers, facing);
  if (glm::dot(palm_normal, palm_normal) < 1e-6f) palm_normal = glm::cross(fingers, left);
  palm_normal = glm::normalize(palm_normal);
  // Bind hand: fingers along +X (left) / -X (right), palm facing -Y.
  const glm::vec3 x = side == Side::left ? fingers : -fingers;
  const glm::vec3 y = -palm_normal;
  const glm::vec3 z = glm::cross(x, y);
  return glm::normalize(glm::quat_cast(glm::mat3(x, y, z)));
}

namespace {

// The pelvis placement every limb goal is measured from.
struct Stance {
  glm::vec3 pelvis_pos;
  float pelvis_yaw;
  glm::quat heading;  // yaw_rotation(pelvis_yaw)
};

// A track's value, and whether the track has keys at all (an empty one gives the
// documented default instead, see default_palm_position()).
const TrackValue& value_of(const PoseSample& out, TrackId id) { return out.tracks[static_cast<size_t>(id)]; }
bool has_keys(const Performance& perf, TrackId id) { return !track_of(perf, id).keys.empty(); }

// What the sampler asks of one limb solve (the rest of its LimbIkJob is fixed).
struct LimbGoal {
  glm::vec3 position;
  glm::quat rotation;
  std::optional<glm::vec3> pole;  // none: the IK's default
  float swivel;
};

// A leg's goal: the ankle above the foot track's sole point, the foot flat and turned to
// its yaw, the knee pointing between the toes and the hips. `parent_model`: the pelvis.
LimbGoal leg_goal(Limb limb, const glm::mat4& parent_model, const Performance& perf, const Skeleton& skel,
                  const PoseSample& out, const Stance& stance) {
  const Side side = limb_side(limb);
  const LimbJoints lj = limb_joints(limb);
  const TrackId foot = side == Side::left ? TrackId::left_foot : TrackId::right_foot;
  glm::vec3 sole;
  float yaw;
  if (has_keys(perf, foot)) {
    sole = value_of(out, foot).position;
    yaw = value_of(out, foot).yaw;
  } else {
    const glm::vec3 bind_sole = skel.bind_position(lj.end) + skel.sole_offset();
    sole = stance.pelvis_pos + stance.heading * (bind_sole - skel.bind_position(joint::pelvis));
    yaw = stance.pelvis_yaw;
  }
  LimbGoal goal;
  // A flat foot turned to its yaw; the ankle sits above the sole point.
  goal.rotation = yaw_rotation(yaw);
  goal.position = sole - goal.rotation * skel.sole_offset();
  goal.swivel = value_of(out, side == Side::left ? TrackId::left_leg_swivel : TrackId::right_leg_swivel).position.x;
  // The knee points between the toes and the hips (the default pole follows the
  // pelvis alone), so a turned foot shares its yaw between the hip and the ankle.
  const float knee_yaw = stance.pelvis_yaw + 0.5f * remainder_turn(yaw - stance.pelvis_yaw);
  const glm::quat knee_heading = yaw_rotation(knee_yaw);
  const glm::vec3 hip_offset = skel.bind_local()[static_cast<size_t>(lj.root)].translation;
  const glm::vec3 hip = glm::vec3(parent_model * glm::vec4(hip_offset, 1.0f));
  glm::vec3 axis = goal.position - hip;
  const float axis_len = glm::length(axis);
  axis = axis_len > 1e-5f ? axis / axis_len : glm::vec3(0.0f, -1.0f, 0.0f);
  goal.pole = glm::cross(axis, rotate_x(knee_heading, 1.0f)) + rotate_z(knee_heading, 0.1f);
  return goal;
}

// An arm's goal: the wrist behind the hand track's palm centre, gripping the lion head
// (grip_rotation()); the elbow takes the IK's default pole. `parent_model`: the clavicle.
LimbGoal arm_goal(Limb limb, const glm::mat4& parent_model, const Performance& perf, const Skeleton& skel,
                  const PoseSample& out, const Stance& stance) {
  const Side side = limb_side(limb);
  const TrackId hand = side == Side::left ? TrackId::left_hand : TrackId::right_hand;
  const glm::vec3 palm_local = has_keys(perf, hand) ? value_of(out, hand).position : default_palm_position(skel, side);
  const glm::vec3 palm = stance.pelvis_pos + stance.heading * palm_local;
  const glm::vec3 shoulder_offset = skel.bind_local()[static_cast<size_t>(limb_joints(limb).root)].translation;
  const glm::vec3 shoulder = glm::vec3(parent_model * glm::vec4(shoulder_offset, 1.0f));
  LimbGoal goal;
  goal.rotation = grip_rotation(side, stance.heading, shoulder, palm);
  goal.position = palm - goal.rotation * skel.grip_offset(side);
  goal.swivel = value_of(out, side == Side::left ? TrackId::left_arm_swivel : TrackId::right_arm_swivel).position.x;
  return goal;
}

}  // namespace

bool SamplePoseJob::validate() const {
  return performance != nullptr && skeleton != nullptr && output != nullptr && std::isfinite(time);
}

bool SamplePoseJob::run() const {
  if (!validate()) return false;
  const Performance& perf = *performance;
  const Skeleton& skel = *skeleton;
  PoseSample& out = *output;
  out.time = time;
  // The output's previous segments are the hints: the next frame is nearly always in them.
  evaluate_tracks(perf.timeline, time, perf.g, out.tracks);

  // Pelvis: its local transform is its world placement.
  Stance stance;
  stance.pelvis_pos = has_keys(perf, TrackId::pelvis) ? value_of(out, TrackId::pelvis).position
                                                      : glm::vec3(0.0f, skel.pelvis_height(), 0.0f);
  stance.pelvis_yaw = has_keys(perf, TrackId::pelvis) ? value_of(out, TrackId::pelvis).yaw : perf.start_yaw;
  stance.heading = yaw_rotation(stance.pelvis_yaw);

  const auto bind = skel.bind_local();
  std::copy(bind.begin(), bind.end(), out.local.begin());
  out.local[joint::pelvis] = {stance.pelvis_pos, stance.heading};

  // The chain from the pelvis to both clavicles (the arms' IK parents).
  const auto parents = skel.parents();
  place(out, parents, kChain);

  // Every goal first, then the four solves: the goals of different limbs do not wait
  // on one another (nor on any solve), so their square roots and divisions overlap.
  auto job = [&](size_t li) {
    const Limb limb = kLimbs[li];
    const glm::mat4& parent_model = out.model[static_cast<size_t>(limb_joints(limb).parent)];
    const LimbGoal goal = is_leg(limb) ? leg_goal(limb, parent_model, perf, skel, out, stance)
                                       : arm_goal(limb, parent_model, perf, skel, out, stance);
    return LimbIkJob{.skeleton = &skel,
                     .limb = limb,
                     .parent_model = parent_model,
                     .goal_position = goal.position,
                     .goal_rotation = goal.rotation,
                     .pole = goal.pole,
                     .swivel = goal.swivel,
                     .apply_limits = apply_limits,
                     .limits = &sampling_limits()[li],
                     .pose = out.local,
                     .result = &out.ik[li]};
  };
  const std::array<LimbIkJob, 4> jobs = {job(0), job(1), job(2), job(3)};
  for (size_t li = 0; li < kLimbs.size(); ++li) {
    if (!jobs[li].run()) {
      // Only a non-finite goal fails (the loader rejects those); keep the bind limb.
      out.ik[li] = IkResult{};
    }
  }

  // FK for the joints below the chain (its five are placed already, from the same
  // locals: the limb solves change only the limbs' rotations).
  place(out, parents, kBelowChain);

  out.lion_head = lion_head_frame(skel, out.model[joint::left_wrist], out.model[joint::right_wrist],
                                  out.model[joint::chest]);

  for (Side side : {Side::left, Side::right}) {
    const size_t s = static_cast<size_t>(side);
    const int ankle = side == Side::left ? joint::left_ankle : joint::right_ankle;
    out.contacts[s] = glm::vec3(out.model[static_cast<size_t>(ankle)] * glm::vec4(skel.sole_offset(), 1.0f));
    const TrackId foot = side == Side::left ? TrackId::left_foot : TrackId::right_foot;
    const auto& keys = track_of(perf, foot).keys;
    out.planted[s] = -1;
    const int pole_id = resting_pole(keys, value_of(out, foot).segment);
    if (pole_id >= 0) {
      const Pole* pole = perf.find_pole(pole_id);
      if (pole && on_pole_top(*pole, value_of(out, foot).position)) out.planted[s] = pole_id;
    }
  }
  return true;
}

Performance make_stepping_performance(int keys_per_track) {
  Performance p;
  p.name = "stepping";
  p.poles = {Pole{0, {0.1f, 0.0f}, 1.2f, 0.15f}, Pole{1, {-0.1f, 0.0f}, 1.2f, 0.15f},
             Pole{2, {0.1f, 0.45f}, 1.3f, 0.15f}, Pole{3, {-0.1f, 0.45f}, 1.3f, 0.15f}};
  p.start_left_pole = 0;
  p.start_right_pole = 3;
  const int n = std::max(keys_per_track, 1);
  // Which pole each foot stands on at key i (i % 4): the left moves on 1->2 and 3->0,
  // the right on 0->1 and 2->3, so one foot is always resting.
  constexpr int kLeft[4] = {0, 0, 2, 2};
  constexpr int kRight[4] = {3, 1, 1, 3};
  for (auto& track : p.timeline.tracks) track.keys.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = 0.5 * i;
    const Pole& lp = p.poles[static_cast<size_t>(kLeft[i % 4])];
    const Pole& rp = p.poles[static_cast<size_t>(kRight[i % 4])];
    auto add = [&](TrackId id, Poser poser, glm::vec3 position, int pole) {
      Key k;
      k.time = t;
      k.poser = poser;
      k.position = position;
      k.pole = pole;
      p.timeline.track(id).keys.push_back(k);
    };
    add(TrackId::left_foot, Poser::PF3, lp.top(), lp.id);
    add(TrackId::right_foot, Poser::PF3, rp.top(), rp.id);
    const glm::vec3 mid = (lp.top() + rp.top()) * 0.5f;
    add(TrackId::pelvis, Poser::PT1, mid + glm::vec3(0.0f, 0.78f - 0.03f * static_cast<float>(i % 2), 0.0f), -1);
    const float lift = (i % 2) ? 0.12f : 0.0f;
    add(TrackId::left_hand, Poser::PH1, glm::vec3(0.20f, 0.28f + lift, 0.36f), -1);
    add(TrackId::right_hand, Poser::PH1, glm::vec3(-0.20f, 0.28f + lift, 0.36f), -1);
    const float sway = deg_to_rad((i % 2) ? 8.0f : -4.0f);
    add(TrackId::left_arm_swivel, Poser::manual, glm::vec3(sway, 0.0f, 0.0f), -1);
    add(TrackId::right_arm_swivel, Poser::manual, glm::vec3(-sway, 0.0f, 0.0f), -1);
    add(TrackId::left_leg_swivel, Poser::manual, glm::vec3(0.5f * sway, 0.0f, 0.0f), -1);
    add(TrackId::right_leg_swivel, Poser::manual, glm::vec3(-0.5f * sway, 0.0f, 0.0f), -1);
  }
  return p;
}

int frame_count(double duration, double fps) {
  if (!(fps > 0.0) || !(duration >= 0.0) || !(duration * fps <= 1e9)) return 0;
  // A frame that lands within a microsecond of the end counts (0.1 * 30 is 3.0000000004).
  return static_cast<int>(std::floor(duration * fps + 1e-6)) + 1;
}

}  // namespace meihua
