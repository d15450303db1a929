#include "core/anim/rig.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <random>

namespace meihua {
namespace {

TEST(Rig, NamesRoundTripAndParentsComeFirst) {
  const Skeleton s;
  for (int j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(Skeleton::find(joint_name(j)), j);
    EXPECT_LT(s.parents()[static_cast<size_t>(j)], j);
  }
  EXPECT_EQ(Skeleton::find("no_such_joint"), -1);
  EXPECT_EQ(s.parents()[joint::pelvis], -1);
}

TEST(Rig, ProportionsAndSymmetry) {
  const Skeleton s;
  // Feet on the floor: the sole point under each ankle is at y = 0.
  for (int ankle : {joint::left_ankle, joint::right_ankle}) {
    const glm::vec3 sole = glm::vec3(s.bind_model()[static_cast<size_t>(ankle)] * glm::vec4(s.sole_offset(), 1.0f));
    EXPECT_NEAR(sole.y, 0.0f, 1e-6f);
  }
  EXPECT_GT(s.bind_position(joint::head).y, 1.4f);
  EXPECT_LT(s.bind_position(joint::head).y, 1.70f);
  // Left is +X and mirrors right.
  for (auto [l, r] : {std::pair{joint::left_wrist, joint::right_wrist}, std::pair{joint::left_toe, joint::right_toe}}) {
    EXPECT_GT(s.bind_position(l).x, 0.0f);
    EXPECT_NEAR(s.bind_position(l).x, -s.bind_position(r).x, 1e-6f);
    EXPECT_NEAR(s.bind_position(l).y, s.bind_position(r).y, 1e-6f);
  }
  // Toes point forward (+Z).
  EXPECT_GT(s.bind_position(joint::left_toe).z, s.bind_position(joint::left_ankle).z);
  // Bone lengths scale with height.
  const Skeleton tall(Proportions{2.0f});
  EXPECT_NEAR(tall.bone_length(joint::left_knee) / s.bone_length(joint::left_knee), 2.0f / 1.7f, 1e-5f);
  // Upper arm 0.175 h, thigh 0.225 h.
  EXPECT_NEAR(s.bone_length(joint::left_elbow), 0.175f * 1.7f, 1e-5f);
  EXPECT_NEAR(s.bone_length(joint::right_knee), 0.225f * 1.7f, 1e-5f);
}

TEST(Rig, LocalToModelMatchesBindAndRejectsBadInput) {
  const Skeleton s;
  const std::vector<Transform> pose = bind_pose(s);
  std::vector<glm::mat4> model(kJointCount);
  LocalToModelJob job{s.parents(), pose, glm::mat4(1.0f), model};
  ASSERT_TRUE(job.validate());
  ASSERT_TRUE(job.run());
  for (int j = 0; j < kJointCount; ++j) {
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(model[static_cast<size_t>(j)][c][r], s.bind_model()[static_cast<size_t>(j)][c][r], 1e-6f);
    }
  }
  // Output too small.
  std::vector<glm::mat4> small(3);
  EXPECT_FALSE((LocalToModelJob{s.parents(), pose, glm::mat4(1.0f), small}.run()));
  // Local and parents disagree.
  EXPECT_FALSE((LocalToModelJob{s.parents(), std::span(pose).first(5), glm::mat4(1.0f), model}.run()));
  // A child before its parent.
  std::vector<int16_t> bad(s.parents().begin(), s.parents().end());
  bad[1] = 4;
  EXPECT_FALSE((LocalToModelJob{bad, pose, glm::mat4(1.0f), model}.run()));
}

TEST(Rig, RootTransformAndRotationPropagate) {
  const Skeleton s;
  std::vector<Transform> pose = bind_pose(s);
  // Bend the left elbow 90 degrees about +Y: the wrist swings from +X to -Z... or +Z.
  pose[joint::left_elbow].rotation = glm::angleAxis(kPi / 2, glm::vec3(0, 1, 0));
  std::vector<glm::mat4> model(kJointCount);
  const glm::mat4 root = glm::translate(glm::mat4(1.0f), glm::vec3(1, 2, 3));
  ASSERT_TRUE((LocalToModelJob{s.parents(), pose, root, model}.run()));
  const glm::vec3 elbow = glm::vec3(model[joint::left_elbow][3]);
  const glm::vec3 wrist = glm::vec3(model[joint::left_wrist][3]);
  EXPECT_NEAR(glm::length(wrist - elbow), s.bone_length(joint::left_wrist), 1e-5f);
  EXPECT_NEAR(wrist.z - elbow.z, -s.bone_length(joint::left_wrist), 1e-5f);  // +X rotated +90 about Y is -Z
  EXPECT_NEAR(glm::vec3(model[joint::pelvis][3]).x, 1.0f, 1e-6f);
}

TEST(Rig, LionHeadSitsBetweenTheHandsFacingForward) {
  const Skeleton s;
  const glm::mat4 chest = s.bind_model()[joint::chest];
  glm::mat4 lw = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 1.5f, 0.4f));
  glm::mat4 rw = glm::translate(glm::mat4(1.0f), glm::vec3(-0.25f, 1.5f, 0.4f));
  const Transform head = lion_head_frame(s, lw, rw, chest);
  const glm::vec3 lg = glm::vec3(lw * glm::vec4(s.grip_offset(Side::left), 1));
  const glm::vec3 rg = glm::vec3(rw * glm::vec4(s.grip_offset(Side::right), 1));
  EXPECT_NEAR(glm::length(head.translation - (lg + rg) * 0.5f), 0.0f, 1e-6f);
  const glm::vec3 fwd = head.rotation * glm::vec3(0, 0, 1);
  const glm::vec3 up = head.rotation * glm::vec3(0, 1, 0);
  EXPECT_NEAR(fwd.z, 1.0f, 1e-5f);
  EXPECT_NEAR(up.y, 1.0f, 1e-5f);
  // Tilting the hands (left hand higher) rolls the head.
  lw = glm::translate(glm::mat4(1.0f), glm::vec3(0.25f, 1.7f, 0.4f));
  const Transform rolled = lion_head_frame(s, lw, rw, chest);
  const glm::vec3 axis = glm::normalize(glm::vec3(lw * glm::vec4(s.grip_offset(Side::left), 1)) - rg);
  EXPECT_NEAR((rolled.rotation * glm::vec3(1, 0, 0)).y, axis.y, 1e-5f);
  EXPECT_GT(axis.y, 0.25f);
  // Degenerate: both hands at one point never gives NaN.
  const Transform same = lion_head_frame(s, rw, rw * glm::translate(glm::mat4(1.0f), s.grip_offset(Side::left) * -2.0f), chest);
  EXPECT_TRUE(is_finite(same.rotation));
}

TEST(Transform, AxisRotationsAndRemainderAreGlmsAndLibms) {
  // The shortcuts promise the same floats as what they stand for, not just close ones.
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  for (int i = 0; i < 2000; ++i) {
    const glm::quat q = glm::normalize(glm::quat(d(rng), d(rng), d(rng), d(rng)));
    const float s = i % 3 == 0 ? 1.0f : 2.0f * d(rng);
    EXPECT_EQ(rotate_x(q, s), q * glm::vec3(s, 0.0f, 0.0f)) << i;
    EXPECT_EQ(rotate_z(q, s), q * glm::vec3(0.0f, 0.0f, s)) << i;
    const float yaw = 10.0f * d(rng);
    EXPECT_EQ(remainder_turn(yaw), std::remainder(yaw, 2.0f * kPi)) << yaw;
  }
  EXPECT_EQ(remainder_turn(kPi), std::remainder(kPi, 2.0f * kPi));
  EXPECT_EQ(remainder_turn(-kPi), std::remainder(-kPi, 2.0f * kPi));
  EXPECT_TRUE(std::isnan(remainder_turn(std::numeric_limits<float>::infinity())));
}

}  // namespace
}  // namespace meihua
