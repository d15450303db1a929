#include "core/anim/ik.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_inverse.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace meihua {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  glm::quat q(g(rng), g(rng), g(rng), g(rng));
  return glm::normalize(q);
}

glm::vec3 random_direction(std::mt19937& rng) {
  std::normal_distribution<float> g(0.0f, 1.0f);
  glm::vec3 v;
  do {
    v = glm::vec3(g(rng), g(rng), g(rng));
  } while (glm::dot(v, v) < 1e-4f);
  return glm::normalize(v);
}

// Angle of the rotation taking a to b, robust near zero.
float rotation_angle(const glm::quat& a, const glm::quat& b) {
  const glm::quat d = glm::conjugate(a) * b;
  return 2.0f * std::atan2(glm::length(glm::vec3(d.x, d.y, d.z)), std::fabs(d.w));
}

// Swing (angle of the axis from bind) and swing-twist twist about `axis`, computed
// here independently of the solver.
struct SwingTwist {
  float swing, twist;
};
SwingTwist swing_twist(glm::quat q, const glm::vec3& axis) {
  if (q.w < 0.0f) q = -q;
  const glm::vec3 moved = q * axis;
  const float swing = std::acos(std::clamp(glm::dot(moved, axis), -1.0f, 1.0f));
  const float twist = 2.0f * std::atan2(glm::dot(glm::vec3(q.x, q.y, q.z), axis), q.w);
  return {swing, twist};
}

std::vector<glm::mat4> forward(const Skeleton& s, const std::vector<Transform>& pose) {
  std::vector<glm::mat4> model(kJointCount);
  LocalToModelJob fk{s.parents(), pose, glm::mat4(1.0f), model};
  EXPECT_TRUE(fk.run());
  return model;
}

glm::vec3 position(const glm::mat4& m) { return glm::vec3(m[3]); }
glm::quat orientation(const glm::mat4& m) { return glm::normalize(glm::quat_cast(glm::mat3(m))); }

// A random body pose: the pelvis anywhere on stage, spine, chest and clavicles turned.
std::vector<Transform> random_body(const Skeleton& s, std::mt19937& rng) {
  std::vector<Transform> pose = bind_pose(s);
  std::uniform_real_distribution<float> xz(-4.0f, 4.0f), y(0.3f, 3.0f);
  pose[joint::pelvis].translation = glm::vec3(xz(rng), y(rng), xz(rng));
  for (int j : {int(joint::pelvis), int(joint::spine), int(joint::chest), int(joint::left_clavicle),
                int(joint::right_clavicle)}) {
    pose[static_cast<size_t>(j)].rotation = random_rotation(rng);
  }
  return pose;
}

struct Scene {
  Skeleton skeleton;
  std::vector<Transform> pose = bind_pose(skeleton);
  std::vector<glm::mat4> model = forward(skeleton, pose);
};

LimbIkJob job_for(const Scene& st, std::vector<Transform>& pose, Limb limb, const std::vector<glm::mat4>& model) {
  LimbIkJob job;
  job.skeleton = &st.skeleton;
  job.limb = limb;
  job.parent_model = model[static_cast<size_t>(limb_joints(limb).parent)];
  job.pose = pose;
  return job;
}

float length_l1(const Skeleton& s, Limb limb) { return s.bone_length(limb_joints(limb).mid); }
float length_l2(const Skeleton& s, Limb limb) { return s.bone_length(limb_joints(limb).end); }

bool pose_finite(const std::vector<Transform>& pose) {
  for (const Transform& t : pose) {
    if (!is_finite(t.translation) || !is_finite(t.rotation)) return false;
  }
  return true;
}

// ---- validity ---------------------------------------------------------------------

TEST(LimbIk, RejectsBadInputAndWritesNothing) {
  Scene st;
  std::vector<Transform> pose = st.pose;
  const std::vector<Transform> before = pose;
  IkResult result;
  result.shortfall = 123.0f;
  LimbIkJob good = job_for(st, pose, Limb::left_leg, st.model);
  good.goal_position = position(st.model[joint::left_ankle]) + glm::vec3(0.0f, 0.1f, 0.1f);
  good.result = &result;
  ASSERT_TRUE(good.validate());

  std::vector<LimbIkJob> bad;
  auto with = [&](auto change) {
    LimbIkJob j = good;
    change(j);
    bad.push_back(j);
  };
  with([](LimbIkJob& j) { j.skeleton = nullptr; });
  with([&](LimbIkJob& j) { j.pose = std::span<Transform>(pose.data(), 5); });
  with([](LimbIkJob& j) { j.pose = {}; });
  with([](LimbIkJob& j) { j.goal_position.y = kNaN; });
  with([](LimbIkJob& j) { j.goal_position.x = std::numeric_limits<float>::infinity(); });
  with([](LimbIkJob& j) { j.goal_rotation.w = kNaN; });
  with([](LimbIkJob& j) { j.goal_rotation = glm::quat(0.0f, 0.0f, 0.0f, 0.0f); });
  with([](LimbIkJob& j) { j.pole = glm::vec3(kNaN, 0.0f, 1.0f); });
  with([](LimbIkJob& j) { j.pole = glm::vec3(0.0f); });
  with([](LimbIkJob& j) { j.swivel = kNaN; });
  with([](LimbIkJob& j) { j.parent_model[3][1] = kNaN; });
  with([](LimbIkJob& j) { j.parent_model[1][1] = kNaN; });
  with([](LimbIkJob& j) { j.parent_model = glm::scale(j.parent_model, glm::vec3(2.0f)); });   // not rigid
  with([](LimbIkJob& j) { j.parent_model = glm::scale(j.parent_model, glm::vec3(-1.0f, 1.0f, 1.0f)); });  // mirror
  with([](LimbIkJob& j) { j.limb = static_cast<Limb>(7); });
  static JointLimits nan_limits;
  nan_limits.root_swing_max = kNaN;
  with([](LimbIkJob& j) { j.limits = &nan_limits; });
  static JointLimits crossed_limits;
  crossed_limits.swivel_min = 1.0f;
  crossed_limits.swivel_max = -1.0f;
  with([](LimbIkJob& j) { j.limits = &crossed_limits; });
  std::vector<Transform> stretched = st.pose;
  stretched[joint::left_knee].translation *= 1.1f;  // bones never stretch
  with([&](LimbIkJob& j) { j.pose = stretched; });
  std::vector<Transform> nan_pose = st.pose;
  nan_pose[joint::left_hip].translation.x = kNaN;
  with([&](LimbIkJob& j) { j.pose = nan_pose; });

  for (size_t i = 0; i < bad.size(); ++i) {
    EXPECT_FALSE(bad[i].validate()) << "case " << i;
    EXPECT_FALSE(bad[i].run()) << "case " << i;
  }
  for (size_t j = 0; j < pose.size(); ++j) {
    EXPECT_EQ(pose[j].rotation, before[j].rotation);
    EXPECT_EQ(pose[j].translation, before[j].translation);
  }
  EXPECT_EQ(result.shortfall, 123.0f);
  // Optional inputs really are optional: no result, explicit limits, a pole.
  LimbIkJob minimal = good;
  minimal.result = nullptr;
  EXPECT_TRUE(minimal.run());
  EXPECT_TRUE(pose_finite(pose));
}

// ---- conventions -------------------------------------------------------------------

TEST(LimbIk, HingesAndDefaultLimitsLookHuman) {
  for (Limb limb : kLimbs) {
    const glm::vec3 h = limb_hinge_axis(limb);
    EXPECT_NEAR(glm::length(h), 1.0f, 1e-6f);
    const JointLimits l = limits_for(limb);
    EXPECT_GT(l.mid_flex_max, deg_to_rad(120.0f));
    EXPECT_LE(l.mid_flex_max, kPi);
    EXPECT_LT(l.swivel_min, 0.0f);
    EXPECT_GT(l.swivel_max, 0.0f);
    EXPECT_LT(l.root_twist_min, 0.0f);
    EXPECT_GT(l.root_twist_max, 0.0f);
  }
  // Mirror images: right twists are the left ones negated.
  for (auto [l, r] : {std::pair{Limb::left_arm, Limb::right_arm}, std::pair{Limb::left_leg, Limb::right_leg}}) {
    EXPECT_EQ(limits_for(l).root_twist_min, -limits_for(r).root_twist_max);
    EXPECT_EQ(limits_for(l).end_twist_max, -limits_for(r).end_twist_min);
    EXPECT_EQ(limits_for(l).swivel_min, limits_for(r).swivel_min);
  }
  EXPECT_LT(limits_for(Limb::left_leg).root_swing_max, limits_for(Limb::left_arm).root_swing_max);
}

TEST(LimbIk, BindGoalGivesTheBindLegs) {
  Scene st;
  for (Limb limb : {Limb::left_leg, Limb::right_leg}) {
    std::vector<Transform> pose = st.pose;
    LimbIkJob job = job_for(st, pose, limb, st.model);
    const LimbJoints lj = limb_joints(limb);
    job.goal_position = position(st.model[static_cast<size_t>(lj.end)]);
    IkResult r;
    job.result = &r;
    ASSERT_TRUE(job.run());
    EXPECT_TRUE(r.reached);
    EXPECT_FALSE(r.limited);
    for (int j : {lj.root, lj.mid, lj.end}) {
      EXPECT_LT(rotation_angle(pose[static_cast<size_t>(j)].rotation, glm::identity<glm::quat>()), 1e-3f) << joint_name(j);
    }
  }
}

TEST(LimbIk, DefaultPoleKneesForwardElbowsDownAndOut) {
  std::mt19937 rng(5);
  Scene st;
  for (int trial = 0; trial < 50; ++trial) {
    // Any stage placement and heading: "forward" is the pelvis' own +Z.
    std::vector<Transform> body = st.pose;
    body[joint::pelvis].translation = glm::vec3(trial * 0.1f, 1.0f, -trial * 0.05f);
    body[joint::pelvis].rotation = glm::angleAxis(0.3f * trial, glm::vec3(0, 1, 0));
    const std::vector<glm::mat4> model = forward(st.skeleton, body);
    for (Limb limb : {Limb::left_leg, Limb::right_leg}) {
      std::vector<Transform> pose = body;
      LimbIkJob job = job_for(st, pose, limb, model);
      const LimbJoints lj = limb_joints(limb);
      const glm::mat4& pelvis = model[joint::pelvis];
      const glm::vec3 hip = position(model[static_cast<size_t>(lj.root)]);
      job.goal_position = hip + glm::vec3(pelvis * glm::vec4(0.0f, -0.6f, 0.05f, 0.0f));  // a crouch
      job.goal_rotation = orientation(pelvis);  // foot flat, toes forward
      IkResult r;
      job.result = &r;
      ASSERT_TRUE(job.run());
      EXPECT_FALSE(r.limited);  // a crouch is inside the default limits
      const std::vector<glm::mat4> m = forward(st.skeleton, pose);
      const glm::mat4 to_pelvis = glm::affineInverse(pelvis);
      const glm::vec3 k = glm::vec3(to_pelvis * glm::vec4(position(m[static_cast<size_t>(lj.mid)]), 1.0f));
      const glm::vec3 h = glm::vec3(to_pelvis * glm::vec4(hip, 1.0f));
      const glm::vec3 a = glm::vec3(to_pelvis * glm::vec4(position(m[static_cast<size_t>(lj.end)]), 1.0f));
      // Knee ahead of the hip-ankle line, and the shin folds backward.
      EXPECT_GT(k.z - 0.5f * (h.z + a.z), 0.1f) << limb_name(limb);
      EXPECT_LT(a.z, k.z);
      EXPECT_NEAR(k.x, h.x, 0.02f);  // in the sagittal plane of the hip
    }
    for (Limb limb : {Limb::left_arm, Limb::right_arm}) {
      std::vector<Transform> pose = body;
      LimbIkJob job = job_for(st, pose, limb, model);
      const LimbJoints lj = limb_joints(limb);
      const glm::mat4& chest = model[joint::chest];
      const glm::vec3 shoulder = position(model[static_cast<size_t>(lj.root)]);
      // Holding the lion head: hands in front of the chest, a bit inward.
      const float out = limb_side(limb) == Side::left ? 1.0f : -1.0f;
      job.goal_position = shoulder + glm::vec3(chest * glm::vec4(-0.1f * out, -0.05f, 0.35f, 0.0f));
      job.goal_rotation = orientation(chest);
      job.apply_limits = false;
      ASSERT_TRUE(job.run());
      const std::vector<glm::mat4> m = forward(st.skeleton, pose);
      const glm::mat4 to_chest = glm::affineInverse(chest);
      const glm::vec3 e = glm::vec3(to_chest * glm::vec4(position(m[static_cast<size_t>(lj.mid)]), 1.0f));
      const glm::vec3 s = glm::vec3(to_chest * glm::vec4(shoulder, 1.0f));
      const glm::vec3 w = glm::vec3(to_chest * glm::vec4(position(m[static_cast<size_t>(lj.end)]), 1.0f));
      const glm::vec3 mid_line = 0.5f * (s + w);
      EXPECT_LT(e.y - mid_line.y, -0.08f) << limb_name(limb);   // elbow well below the line
      EXPECT_GT(out * (e.x - mid_line.x), 0.01f) << limb_name(limb);  // and out to the side
      // With the default limits and a straight wrist this natural pose is feasible as is.
      std::vector<Transform> limited_pose = body;
      LimbIkJob with_limits = job;
      with_limits.pose = limited_pose;
      with_limits.apply_limits = true;
      with_limits.goal_rotation = orientation(m[static_cast<size_t>(lj.mid)]);
      IkResult r;
      with_limits.result = &r;
      ASSERT_TRUE(with_limits.run());
      EXPECT_FALSE(r.limited) << limb_name(limb);
      EXPECT_EQ(r.swivel, 0.0f);
      EXPECT_LE(glm::distance(position(forward(st.skeleton, limited_pose)[static_cast<size_t>(lj.mid)]),
                              position(m[static_cast<size_t>(lj.mid)])), 1e-5f);
      EXPECT_GT(out * (e.x - mid_line.x), 0.01f) << limb_name(limb);  // and out to the side
    }
  }
}

// ---- the numbers -------------------------------------------------------------------

TEST(LimbIk, RandomReachableGoalsAreMetExactly) {
  std::mt19937 rng(2024);
  Scene st;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(-kPi, kPi);
  int near_straight = 0, near_folded = 0;
  for (int i = 0; i < 10000; ++i) {
    const Limb limb = kLimbs[static_cast<size_t>(i % 4)];
    const LimbJoints lj = limb_joints(limb);
    std::vector<Transform> pose = random_body(st.skeleton, rng);
    const std::vector<glm::mat4> model = forward(st.skeleton, pose);
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    // Root position in model space: parent * root translation.
    const glm::vec3 root = glm::vec3(model[static_cast<size_t>(lj.parent)] *
                                     glm::vec4(pose[static_cast<size_t>(lj.root)].translation, 1.0f));
    const float lo = std::fabs(l1 - l2), hi = l1 + l2;
    float d = lo + (hi - lo) * unit(rng);
    if (i % 50 == 1) {
      d = hi * (1.0f - 1e-6f);
      ++near_straight;
    }
    if (i % 50 == 2) {
      d = lo * (1.0f + 1e-4f);
      ++near_folded;
    }
    LimbIkJob job = job_for(st, pose, limb, model);
    job.apply_limits = false;
    job.goal_position = root + d * random_direction(rng);
    job.goal_rotation = random_rotation(rng);
    job.swivel = angle(rng);
    if (i % 3 == 0) job.pole = random_direction(rng);
    IkResult r;
    job.result = &r;
    ASSERT_TRUE(job.run()) << i;
    ASSERT_TRUE(pose_finite(pose)) << i;
    const std::vector<glm::mat4> m = forward(st.skeleton, pose);
    const glm::vec3 end = position(m[static_cast<size_t>(lj.end)]);
    ASSERT_LE(glm::distance(end, job.goal_position), 1e-5f) << i << " " << limb_name(limb) << " d " << d;
    ASSERT_LE(rotation_angle(orientation(m[static_cast<size_t>(lj.end)]), job.goal_rotation), 1e-5f) << i;
    // Bones keep their lengths; the root stays where it was.
    EXPECT_NEAR(glm::distance(position(m[static_cast<size_t>(lj.root)]), position(m[static_cast<size_t>(lj.mid)])), l1, 2e-6f);
    EXPECT_NEAR(glm::distance(position(m[static_cast<size_t>(lj.mid)]), end), l2, 2e-6f);
    EXPECT_LE(glm::distance(position(m[static_cast<size_t>(lj.root)]), root), 1e-6f);
    // The elbow/knee is a 1-DOF hinge: rotation about the hinge axis, flexion in [0, pi].
    glm::quat mid = pose[static_cast<size_t>(lj.mid)].rotation;
    const glm::vec3 axis_part(mid.x, mid.y, mid.z);
    EXPECT_LE(glm::length(glm::cross(axis_part, limb_hinge_axis(limb))), 1e-6f);
    EXPECT_GE(glm::dot(axis_part, limb_hinge_axis(limb)) * mid.w, -1e-6f);
    EXPECT_TRUE(r.reached);
    EXPECT_EQ(r.shortfall, 0.0f);
    EXPECT_FALSE(r.limited);
    EXPECT_LE(glm::distance(r.effector, end), 1e-5f);
  }
  EXPECT_GT(near_straight, 0);
  EXPECT_GT(near_folded, 0);
}

TEST(LimbIk, SwivelTurnsTheMidJointAroundTheAxis) {
  std::mt19937 rng(77);
  Scene st;
  std::uniform_real_distribution<float> angle(-3.0f, 3.0f), unit(0.2f, 0.9f);
  for (int i = 0; i < 400; ++i) {
    const Limb limb = kLimbs[static_cast<size_t>(i % 4)];
    const LimbJoints lj = limb_joints(limb);
    std::vector<Transform> body = random_body(st.skeleton, rng);
    const std::vector<glm::mat4> model = forward(st.skeleton, body);
    const glm::vec3 root = glm::vec3(model[static_cast<size_t>(lj.parent)] *
                                     glm::vec4(body[static_cast<size_t>(lj.root)].translation, 1.0f));
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    const glm::vec3 goal = root + (l1 + l2) * unit(rng) * random_direction(rng);
    const glm::quat goal_rotation = random_rotation(rng);
    auto elbow_at = [&](float swivel) {
      std::vector<Transform> pose = body;
      LimbIkJob job = job_for(st, pose, limb, model);
      job.apply_limits = false;
      job.goal_position = goal;
      job.goal_rotation = goal_rotation;
      job.swivel = swivel;
      IkResult r;
      job.result = &r;
      EXPECT_TRUE(job.run());
      EXPECT_NEAR(r.swivel, swivel, 1e-6f);
      return position(forward(st.skeleton, pose)[static_cast<size_t>(lj.mid)]);
    };
    const float phi = angle(rng);
    const glm::vec3 e0 = elbow_at(0.0f), e1 = elbow_at(phi);
    const glm::vec3 n = glm::normalize(goal - root);
    const glm::vec3 c = root + n * glm::dot(e0 - root, n);
    EXPECT_NEAR(glm::dot(e1 - root, n), glm::dot(e0 - root, n), 1e-5f);  // same circle
    const glm::vec3 r0 = e0 - c, r1 = e1 - c;
    const float turned = std::atan2(glm::dot(glm::cross(r0, r1), n), glm::dot(r0, r1));
    // Positive swivel swings outward on either side: counter-clockwise about the
    // root->end axis for the left arm and right leg, clockwise for the others.
    const float sign = (limb == Limb::left_arm || limb == Limb::right_leg) ? 1.0f : -1.0f;
    EXPECT_NEAR(std::remainder(turned - sign * phi, 2.0f * kPi), 0.0f, 2e-4f) << limb_name(limb) << " phi " << phi;
  }
  // And "outward" means it: from the bind body, a small positive swivel moves the
  // elbow/knee away from the midline.
  for (Limb limb : kLimbs) {
    const LimbJoints lj = limb_joints(limb);
    const glm::vec3 root = st.skeleton.bind_position(lj.root);
    const glm::vec3 goal = is_leg(limb) ? root + glm::vec3(0.0f, -0.65f, 0.1f) : root + glm::vec3(0.0f, -0.05f, 0.4f);
    float x[2];
    for (int k = 0; k < 2; ++k) {
      std::vector<Transform> pose = st.pose;
      LimbIkJob job = job_for(st, pose, limb, st.model);
      job.apply_limits = false;
      job.goal_position = goal;
      job.swivel = k == 0 ? 0.0f : 0.3f;
      ASSERT_TRUE(job.run());
      x[k] = position(forward(st.skeleton, pose)[static_cast<size_t>(lj.mid)]).x;
    }
    const float out = limb_side(limb) == Side::left ? 1.0f : -1.0f;
    EXPECT_GT(out * (x[1] - x[0]), 0.01f) << limb_name(limb);
  }
}

TEST(LimbIk, UnreachableGoalsStretchTowardThemAndReportTheShortfall) {
  std::mt19937 rng(9);
  Scene st;
  std::uniform_real_distribution<float> far(1.0001f, 5.0f), near(0.0f, 0.999f);
  for (int i = 0; i < 2000; ++i) {
    const Limb limb = kLimbs[static_cast<size_t>(i % 4)];
    const LimbJoints lj = limb_joints(limb);
    std::vector<Transform> pose = random_body(st.skeleton, rng);
    const std::vector<glm::mat4> model = forward(st.skeleton, pose);
    const glm::vec3 root = glm::vec3(model[static_cast<size_t>(lj.parent)] *
                                     glm::vec4(pose[static_cast<size_t>(lj.root)].translation, 1.0f));
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    const bool too_far = i % 2 == 0;
    const float bound = too_far ? l1 + l2 : std::fabs(l1 - l2);
    float d = bound * (too_far ? far(rng) : near(rng));
    if (i % 100 == 1) d = 0.0f;      // goal exactly at the root
    if (i % 100 == 2) d = 1e6f;      // absurdly far
    const glm::vec3 dir = random_direction(rng);
    LimbIkJob job = job_for(st, pose, limb, model);
    job.apply_limits = false;
    job.goal_position = root + d * dir;
    job.goal_rotation = random_rotation(rng);
    IkResult r;
    job.result = &r;
    ASSERT_TRUE(job.run());
    ASSERT_TRUE(pose_finite(pose)) << i;
    EXPECT_FALSE(r.reached) << i;
    const float want = too_far ? d - (l1 + l2) : std::fabs(l1 - l2) - d;
    EXPECT_NEAR(r.shortfall, want, 1e-6f * std::max(1.0f, d)) << i << " d " << d;
    const std::vector<glm::mat4> m = forward(st.skeleton, pose);
    const glm::vec3 end = position(m[static_cast<size_t>(lj.end)]);
    EXPECT_NEAR(glm::distance(end, r.effector), 0.0f, 1e-5f);
    EXPECT_NEAR(glm::distance(end, position(m[static_cast<size_t>(lj.root)])), bound, 2e-5f);
    if (d > 1e-3f && d < 100.0f) {
      // Aimed along the same axis.
      EXPECT_GT(glm::dot(glm::normalize(end - root), dir), 1.0f - 1e-5f) << i;
    }
    // The end joint still takes the goal orientation.
    EXPECT_LE(rotation_angle(orientation(m[static_cast<size_t>(lj.end)]), job.goal_rotation), 1e-5f);
  }
}

TEST(LimbIk, DegenerateConfigurationsNeverNaN) {
  Scene st;
  for (Limb limb : kLimbs) {
    const LimbJoints lj = limb_joints(limb);
    const glm::vec3 root = st.skeleton.bind_position(lj.root);
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    const std::vector<glm::vec3> axes = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3& axis : axes) {
      for (float d : {l1 + l2, (l1 + l2) * 0.7f, std::fabs(l1 - l2), 0.0f}) {
        for (int pole_kind = 0; pole_kind < 3; ++pole_kind) {
          for (bool limits : {false, true}) {
            std::vector<Transform> pose = st.pose;
            LimbIkJob job = job_for(st, pose, limb, st.model);
            job.apply_limits = limits;
            job.goal_position = root + d * axis;
            if (pole_kind == 1) job.pole = axis;          // pole along the axis
            if (pole_kind == 2) job.pole = -axis * 1e-3f;  // short and opposite
            IkResult r;
            job.result = &r;
            ASSERT_TRUE(job.run());
            ASSERT_TRUE(pose_finite(pose)) << limb_name(limb) << " d " << d;
            ASSERT_TRUE(is_finite(r.effector));
            ASSERT_TRUE(std::isfinite(r.shortfall) && std::isfinite(r.swivel));
            if (!limits && d >= std::fabs(l1 - l2)) {
              EXPECT_TRUE(r.reached) << limb_name(limb) << " d " << d;
            }
          }
        }
      }
    }
  }
}

// ---- limits ------------------------------------------------------------------------

struct LimbAngles {
  SwingTwist root, end;
  float flex;
};
LimbAngles limb_angles(const std::vector<Transform>& pose, Limb limb, const glm::vec3& bone_axis) {
  const LimbJoints lj = limb_joints(limb);
  const glm::quat mid = pose[static_cast<size_t>(lj.mid)].rotation;
  return {swing_twist(pose[static_cast<size_t>(lj.root)].rotation, bone_axis),
          swing_twist(pose[static_cast<size_t>(lj.end)].rotation, bone_axis),
          2.0f * std::atan2(glm::length(glm::vec3(mid.x, mid.y, mid.z)), std::fabs(mid.w))};
}

// Total excess over the bounds, radians (the solver's "violation" when nothing fits).
float limit_excess(const LimbAngles& a, const JointLimits& l) {
  auto over = [](float v, float lo, float hi) { return std::max({0.0f, lo - v, v - hi}); };
  return over(a.root.swing, -1.0f, l.root_swing_max) + over(a.root.twist, l.root_twist_min, l.root_twist_max) +
         over(a.end.swing, -1.0f, l.end_swing_max) + over(a.end.twist, l.end_twist_min, l.end_twist_max) +
         over(a.flex, -1.0f, l.mid_flex_max);
}

float circular_distance(float a, float b) { return std::fabs(std::remainder(a - b, 2.0f * kPi)); }

TEST(LimbIk, LimitsHoldAndTheNearestFeasibleSwivelIsChosen) {
  std::mt19937 rng(31337);
  Scene st;
  std::uniform_real_distribution<float> unit(0.0f, 1.0f), angle(-kPi, kPi), small(-0.6f, 0.6f);
  int limited = 0, free_solves = 0, moved = 0;
  for (int i = 0; i < 400; ++i) {
    const Limb limb = kLimbs[static_cast<size_t>(i % 4)];
    const LimbJoints lj = limb_joints(limb);
    const JointLimits l = limits_for(limb);
    const glm::vec3 bone_axis = glm::normalize(st.skeleton.bind_local()[static_cast<size_t>(lj.mid)].translation);
    std::vector<Transform> body = random_body(st.skeleton, rng);
    const std::vector<glm::mat4> model = forward(st.skeleton, body);
    const glm::mat4& parent = model[static_cast<size_t>(lj.parent)];
    const glm::vec3 root = glm::vec3(parent * glm::vec4(body[static_cast<size_t>(lj.root)].translation, 1.0f));
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    const float dmin = std::sqrt(l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * std::cos(l.mid_flex_max));
    const float d = dmin + (l1 + l2 - dmin) * (0.02f + 0.96f * unit(rng));
    // Goals near the bind direction with a near-bind end rotation (in the parent's
    // frame), so both feasible and infeasible requests occur.
    const glm::quat parent_q = orientation(parent);
    const glm::vec3 local_dir = glm::normalize(bone_axis + 1.2f * random_direction(rng));
    const glm::vec3 goal = root + d * (parent_q * local_dir);
    const glm::quat goal_rotation =
        parent_q * rotation_between(bone_axis, local_dir) * glm::angleAxis(small(rng), random_direction(rng));
    const float request = i % 5 == 0 ? angle(rng) : small(rng);

    std::vector<Transform> pose = body;
    LimbIkJob job = job_for(st, pose, limb, model);
    job.goal_position = goal;
    job.goal_rotation = goal_rotation;
    job.swivel = request;
    IkResult r;
    job.result = &r;
    ASSERT_TRUE(job.run());
    ASSERT_TRUE(pose_finite(pose));
    EXPECT_TRUE(r.reached) << i;
    const std::vector<glm::mat4> m = forward(st.skeleton, pose);
    EXPECT_LE(glm::distance(position(m[static_cast<size_t>(lj.end)]), goal), 1e-5f);
    EXPECT_LE(rotation_angle(orientation(m[static_cast<size_t>(lj.end)]), goal_rotation), 1e-5f);

    // Brute force: solve without limits at 2000 swivels and measure the angles here.
    float nearest_feasible = 10.0f;
    float least_excess = 1e9f;
    for (int k = 0; k < 2000; ++k) {
      const float phi = -kPi + 2.0f * kPi * (k + 0.5f) / 2000.0f;
      if (phi < l.swivel_min || phi > l.swivel_max) continue;
      std::vector<Transform> p = body;
      LimbIkJob free_job = job;
      free_job.pose = p;
      free_job.apply_limits = false;
      free_job.swivel = phi;
      free_job.result = nullptr;
      ASSERT_TRUE(free_job.run());
      const float excess = limit_excess(limb_angles(p, limb, bone_axis), l);
      least_excess = std::min(least_excess, excess);
      if (excess == 0.0f) nearest_feasible = std::min(nearest_feasible, circular_distance(phi, request));
    }
    if (r.limited) {
      ++limited;
      // Nothing feasible on the dense grid either (up to slivers between samples)...
      EXPECT_EQ(nearest_feasible, 10.0f) << i << " " << limb_name(limb);
      // ... and the least violation is no worse than the grid's.
      EXPECT_LE(limit_excess(limb_angles(pose, limb, bone_axis), l), least_excess + 2e-3f) << i;
    } else {
      ++free_solves;
      // Every limited angle inside its bounds (float rounding aside).
      EXPECT_LE(limit_excess(limb_angles(pose, limb, bone_axis), l), 2e-5f) << i << " " << limb_name(limb);
      EXPECT_GE(r.swivel, l.swivel_min - 1e-6f);
      EXPECT_LE(r.swivel, l.swivel_max + 1e-6f);
      // The nearest feasible swivel to the request (the grid's is at most a step farther).
      EXPECT_LE(circular_distance(r.swivel, request), nearest_feasible + 2.0f * kPi / 2000.0f + 1e-5f) << i;
      if (circular_distance(r.swivel, request) > 1e-4f) ++moved;
    }
  }
  // The cases above must all have happened, or the test says nothing.
  EXPECT_GT(limited, 10);
  EXPECT_GT(free_solves, 100);
  EXPECT_GT(moved, 20);
}

TEST(LimbIk, FlexionLimitShrinksTheReach) {
  Scene st;
  for (Limb limb : kLimbs) {
    const LimbJoints lj = limb_joints(limb);
    const JointLimits l = limits_for(limb);
    const glm::vec3 root = st.skeleton.bind_position(lj.root);
    const float l1 = length_l1(st.skeleton, limb), l2 = length_l2(st.skeleton, limb);
    const float dmin = std::sqrt(l1 * l1 + l2 * l2 + 2.0f * l1 * l2 * std::cos(l.mid_flex_max));
    std::vector<Transform> pose = st.pose;
    LimbIkJob job = job_for(st, pose, limb, st.model);
    const glm::vec3 dir = is_leg(limb) ? glm::vec3(0, -1, 0) : glm::vec3(0, 0, 1);
    job.goal_position = root + 0.5f * dmin * dir;
    IkResult r;
    job.result = &r;
    ASSERT_TRUE(job.run());
    EXPECT_FALSE(r.reached);
    EXPECT_NEAR(r.shortfall, 0.5f * dmin, 1e-6f);
    const glm::quat mid = pose[static_cast<size_t>(lj.mid)].rotation;
    EXPECT_NEAR(2.0f * std::atan2(glm::length(glm::vec3(mid.x, mid.y, mid.z)), mid.w), l.mid_flex_max, 1e-5f);
  }
}

}  // namespace
}  // namespace meihua
