// Tests of SamplePoseJob on small hand-made performances.
#include "core/anim/sampler.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace meihua {
namespace {

constexpr float kStand = 0.85f;  // pelvis height above the soles, knees slightly bent

Key key(double t, glm::vec3 position, Interp interp = Interp::bezier, int pole = -1, float yaw = 0.0f) {
  Key k;
  k.time = t;
  k.position = position;
  k.interp = interp;
  k.pole = pole;
  k.yaw = yaw;
  return k;
}

// Two poles side by side; the performer stands on them from t = 0 to 2.
Performance two_poles() {
  Performance p;
  p.poles = {Pole{3, {0.10f, 0.0f}, 1.2f, 0.15f}, Pole{4, {-0.10f, 0.0f}, 1.2f, 0.15f}};
  p.start_left_pole = 3;
  p.start_right_pole = 4;
  auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  pelvis = {key(0.0, {0.0f, 1.2f + kStand, 0.0f}), key(2.0, {0.0f, 1.2f + kStand - 0.1f, 0.02f})};
  p.timeline.track(TrackId::left_foot).keys = {key(0.0, {0.10f, 1.2f, 0.0f}, Interp::bezier, 3),
                                               key(2.0, {0.10f, 1.2f, 0.0f}, Interp::bezier, 3)};
  p.timeline.track(TrackId::right_foot).keys = {key(0.0, {-0.10f, 1.2f, 0.0f}, Interp::hold, 4)};
  return p;
}

PoseSample sample(const Performance& p, double t, const Skeleton& skeleton) {
  PoseSample s;
  EXPECT_TRUE(sample_pose(p, skeleton, t, s));
  return s;
}

glm::vec3 joint_position(const PoseSample& s, int j) { return glm::vec3(s.model[static_cast<size_t>(j)][3]); }

void expect_rigid_bones(const PoseSample& s, const Skeleton& skeleton) {
  for (int j = 1; j < kJointCount; ++j) {
    const int p = skeleton.parents()[static_cast<size_t>(j)];
    const float len = glm::length(joint_position(s, j) - joint_position(s, p));
    EXPECT_NEAR(len, skeleton.bone_length(j), 1e-5f) << joint_name(j);
  }
}

void expect_finite(const PoseSample& s) {
  for (const glm::mat4& m : s.model) {
    for (int c = 0; c < 4; ++c) ASSERT_TRUE(is_finite(glm::vec3(m[c])) && std::isfinite(m[c][3]));
  }
  ASSERT_TRUE(is_finite(s.lion_head.translation) && is_finite(s.lion_head.rotation));
}

TEST(SamplePoseJob, Validate) {
  const Skeleton skeleton;
  const Performance p = two_poles();
  PoseSample s;
  s.time = -7.0;
  SamplePoseJob job;
  job.performance = &p;
  job.skeleton = &skeleton;
  job.output = &s;
  EXPECT_TRUE(job.validate());
  SamplePoseJob no_perf = job;
  no_perf.performance = nullptr;
  EXPECT_FALSE(no_perf.validate());
  EXPECT_FALSE(no_perf.run());
  SamplePoseJob no_skel = job;
  no_skel.skeleton = nullptr;
  EXPECT_FALSE(no_skel.run());
  SamplePoseJob no_out = job;
  no_out.output = nullptr;
  EXPECT_FALSE(no_out.run());
  SamplePoseJob nan_time = job;
  nan_time.time = std::nan("");
  EXPECT_FALSE(nan_time.run());
  SamplePoseJob inf_time = job;
  inf_time.time = INFINITY;
  EXPECT_FALSE(inf_time.run());
  EXPECT_EQ(s.time, -7.0);  // untouched by the refused runs
}

TEST(SamplePoseJob, EmptyTracksGiveTheBindStance) {
  const Skeleton skeleton;
  const Performance empty;
  const PoseSample s = sample(empty, 0.5, skeleton);
  expect_finite(s);
  expect_rigid_bones(s, skeleton);
  EXPECT_NEAR(joint_position(s, joint::pelvis).y, skeleton.pelvis_height(), 1e-6f);
  for (Side side : {Side::left, Side::right}) {
    const int ankle = side == Side::left ? joint::left_ankle : joint::right_ankle;
    const glm::vec3 bind_sole = skeleton.bind_position(ankle) + skeleton.sole_offset();
    EXPECT_NEAR(glm::length(s.contacts[static_cast<size_t>(side)] - bind_sole), 0.0f, 1e-4f);
    EXPECT_EQ(s.planted[static_cast<size_t>(side)], -1);
  }
  // The default palms hold the lion head in front of the chest.
  const glm::vec3 palm_mid = (default_palm_position(skeleton, Side::left) + default_palm_position(skeleton, Side::right)) *
                             0.5f + glm::vec3(0.0f, skeleton.pelvis_height(), 0.0f);
  EXPECT_NEAR(glm::length(s.lion_head.translation - palm_mid), 0.0f, 1e-4f);
  EXPECT_TRUE(s.ik[0].reached && s.ik[1].reached);
}

TEST(SamplePoseJob, FeetStandOnPoleTops) {
  const Skeleton skeleton;
  const Performance p = two_poles();
  for (double t : {0.0, 0.7, 2.0, 5.0}) {
    const PoseSample s = sample(p, t, skeleton);
    expect_finite(s);
    expect_rigid_bones(s, skeleton);
    EXPECT_EQ(s.planted[0], 3) << t;
    EXPECT_EQ(s.planted[1], 4) << t;
    EXPECT_NEAR(glm::length(s.contacts[0] - glm::vec3(0.10f, 1.2f, 0.0f)), 0.0f, 1e-5f) << t;
    EXPECT_NEAR(glm::length(s.contacts[1] - glm::vec3(-0.10f, 1.2f, 0.0f)), 0.0f, 1e-5f) << t;
    for (const IkResult& r : s.ik) EXPECT_TRUE(r.reached) << t;
    // A flat, unturned foot: the ankle sits sole_offset from the sole point.
    const glm::vec3 ankle = joint_position(s, joint::left_ankle);
    EXPECT_NEAR(glm::length(ankle - (glm::vec3(0.10f, 1.2f, 0.0f) - skeleton.sole_offset())), 0.0f, 1e-5f);
    const glm::quat foot = glm::quat_cast(glm::mat3(s.model[joint::left_ankle]));
    EXPECT_NEAR(std::fabs(glm::dot(foot, glm::identity<glm::quat>())), 1.0f, 1e-5f);
  }
}

TEST(SamplePoseJob, FootYawTurnsTheFlatFoot) {
  const Skeleton skeleton;
  Performance p = two_poles();
  for (Key& k : p.timeline.track(TrackId::left_foot).keys) k.yaw = deg_to_rad(30.0f);
  const PoseSample s = sample(p, 1.0, skeleton);
  const glm::quat want = glm::angleAxis(deg_to_rad(30.0f), glm::vec3(0, 1, 0));
  const glm::quat foot = glm::quat_cast(glm::mat3(s.model[joint::left_ankle]));
  EXPECT_NEAR(std::fabs(glm::dot(foot, want)), 1.0f, 1e-5f);
  EXPECT_NEAR(glm::length(s.contacts[0] - glm::vec3(0.10f, 1.2f, 0.0f)), 0.0f, 1e-5f);
}

TEST(SamplePoseJob, HoldKeysStepAndBezierEases) {
  const Skeleton skeleton;
  Performance p;
  auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  pelvis = {key(0.0, {0.0f, 0.85f, 0.0f}, Interp::hold), key(1.0, {0.0f, 0.80f, 0.2f}),
            key(3.0, {0.0f, 0.90f, 0.4f})};
  pelvis[1].ease = Ease::handles(0.6f, 0.2f);
  // Hold: the first key's value until t = 1.
  EXPECT_NEAR(joint_position(sample(p, 0.99, skeleton), joint::pelvis).z, 0.0f, 1e-7f);
  EXPECT_NEAR(joint_position(sample(p, 1.0, skeleton), joint::pelvis).z, 0.2f, 1e-7f);
  // Bezier: the eased fraction of the left key's handles.
  for (double t : {1.25, 2.0, 2.9}) {
    const float f = ease(Ease::handles(0.6f, 0.2f), static_cast<float>((t - 1.0) / 2.0));
    const glm::vec3 want = glm::vec3(0.0f, 0.80f, 0.2f) + (glm::vec3(0.0f, 0.90f, 0.4f) - glm::vec3(0.0f, 0.80f, 0.2f)) * f;
    EXPECT_NEAR(glm::length(joint_position(sample(p, t, skeleton), joint::pelvis) - want), 0.0f, 1e-6f) << t;
  }
}

TEST(SamplePoseJob, BallisticPelvisPeaksAtTheApex) {
  const Skeleton skeleton;
  Performance p;
  p.g = 9.81;
  const double flight = 0.6;
  auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  pelvis = {key(1.0, {0.0f, 2.0f, 0.0f}, Interp::ballistic), key(1.0 + flight, {0.0f, 2.0f, 1.2f})};
  // Level flight: apex g T^2 / 8 above takeoff at half time, horizontal motion uniform.
  const PoseSample apex = sample(p, 1.0 + flight / 2, skeleton);
  EXPECT_NEAR(joint_position(apex, joint::pelvis).y, 2.0 + 9.81 * flight * flight / 8.0, 1e-5);
  EXPECT_NEAR(joint_position(apex, joint::pelvis).z, 0.6f, 1e-5f);
  const PoseSample before = sample(p, 1.0 + flight * 0.45, skeleton);
  const PoseSample after = sample(p, 1.0 + flight * 0.55, skeleton);
  EXPECT_LT(joint_position(before, joint::pelvis).y, joint_position(apex, joint::pelvis).y);
  EXPECT_LT(joint_position(after, joint::pelvis).y, joint_position(apex, joint::pelvis).y);
  EXPECT_NEAR(joint_position(before, joint::pelvis).y, joint_position(after, joint::pelvis).y, 1e-5f);
}

TEST(SamplePoseJob, BeforeFirstAndAfterLastKey) {
  const Skeleton skeleton;
  Performance p;
  p.timeline.track(TrackId::pelvis).keys = {key(1.0, {0.3f, 0.85f, 0.0f}), key(2.0, {0.5f, 0.8f, 1.0f})};
  EXPECT_NEAR(glm::length(joint_position(sample(p, 0.0, skeleton), joint::pelvis) - glm::vec3(0.3f, 0.85f, 0.0f)), 0.0f, 1e-7f);
  EXPECT_NEAR(glm::length(joint_position(sample(p, -5.0, skeleton), joint::pelvis) - glm::vec3(0.3f, 0.85f, 0.0f)), 0.0f, 1e-7f);
  EXPECT_NEAR(glm::length(joint_position(sample(p, 99.0, skeleton), joint::pelvis) - glm::vec3(0.5f, 0.8f, 1.0f)), 0.0f, 1e-7f);
}

TEST(SamplePoseJob, PelvisYawTurnsTheBodyAndCarriesTheHands) {
  const Skeleton skeleton;
  Performance p;
  const float yaw = deg_to_rad(90.0f);
  p.timeline.track(TrackId::pelvis).keys = {key(0.0, {1.0f, 0.85f, 2.0f}, Interp::bezier, -1, yaw)};
  const glm::vec3 left_palm_local(0.25f, 0.35f, 0.30f), right_palm_local(-0.18f, 0.25f, 0.40f);
  p.timeline.track(TrackId::left_hand).keys = {key(0.0, left_palm_local)};
  p.timeline.track(TrackId::right_hand).keys = {key(0.0, right_palm_local)};
  const PoseSample s = sample(p, 0.0, skeleton);
  expect_rigid_bones(s, skeleton);
  const glm::quat heading = glm::angleAxis(yaw, glm::vec3(0, 1, 0));
  const glm::vec3 left_palm = glm::vec3(1.0f, 0.85f, 2.0f) + heading * left_palm_local;
  const glm::vec3 right_palm = glm::vec3(1.0f, 0.85f, 2.0f) + heading * right_palm_local;
  ASSERT_TRUE(s.ik[0].reached && s.ik[1].reached);
  const glm::vec3 got_left = glm::vec3(s.model[joint::left_wrist] * glm::vec4(skeleton.grip_offset(Side::left), 1.0f));
  const glm::vec3 got_right = glm::vec3(s.model[joint::right_wrist] * glm::vec4(skeleton.grip_offset(Side::right), 1.0f));
  EXPECT_NEAR(glm::length(got_left - left_palm), 0.0f, 1e-4f);
  EXPECT_NEAR(glm::length(got_right - right_palm), 0.0f, 1e-4f);
  // The lion head sits between the palms.
  EXPECT_NEAR(glm::length(s.lion_head.translation - (left_palm + right_palm) * 0.5f), 0.0f, 1e-4f);
  // Facing +X now: the chest's forward axis is world +X.
  EXPECT_NEAR(glm::vec3(s.model[joint::chest][2]).x, 1.0f, 1e-5f);
  // Default feet follow the turned pelvis: its left (+X) now points to world -Z.
  EXPECT_LT(s.contacts[0].z, 2.0f - 0.05f);
  EXPECT_GT(s.contacts[1].z, 2.0f + 0.05f);
}

TEST(SamplePoseJob, SwivelTrackMovesTheKneeNotTheFoot) {
  const Skeleton skeleton;
  Performance p = two_poles();
  const PoseSample base = sample(p, 1.0, skeleton);
  p.timeline.track(TrackId::left_leg_swivel).keys = {key(0.0, {deg_to_rad(25.0f), 0.0f, 0.0f})};
  const PoseSample turned = sample(p, 1.0, skeleton);
  EXPECT_GT(glm::length(joint_position(turned, joint::left_knee) - joint_position(base, joint::left_knee)), 0.02f);
  EXPECT_NEAR(glm::length(turned.contacts[0] - base.contacts[0]), 0.0f, 1e-5f);
  EXPECT_NEAR(turned.ik[2].swivel - base.ik[2].swivel, deg_to_rad(25.0f), 1e-3f);
  expect_rigid_bones(turned, skeleton);
}

TEST(SamplePoseJob, PlantedOnlyWhileResting) {
  const Skeleton skeleton;
  Performance p = two_poles();
  p.poles.push_back(Pole{9, {0.10f, 0.6f}, 1.3f, 0.15f});
  auto& left = p.timeline.track(TrackId::left_foot).keys;
  // Rest on 3, lift and move to pole 9 between t = 1 and 1.5, rest there.
  left = {key(0.0, {0.10f, 1.2f, 0.0f}, Interp::bezier, 3), key(1.0, {0.10f, 1.2f, 0.0f}, Interp::bezier, 3),
          key(1.5, {0.10f, 1.3f, 0.6f}, Interp::hold, 9), key(2.5, {0.10f, 1.3f, 0.6f}, Interp::bezier, 9)};
  EXPECT_EQ(sample(p, 0.5, skeleton).planted[0], 3);
  EXPECT_EQ(sample(p, 1.2, skeleton).planted[0], -1);
  EXPECT_EQ(sample(p, 1.5, skeleton).planted[0], 9);
  EXPECT_EQ(sample(p, 2.0, skeleton).planted[0], 9);
  EXPECT_EQ(sample(p, 3.0, skeleton).planted[0], 9);
  // A key that names a pole but floats 1 cm above its top is not planted.
  left = {key(0.0, {0.10f, 1.21f, 0.0f}, Interp::hold, 3)};
  EXPECT_EQ(sample(p, 0.5, skeleton).planted[0], -1);
  // Off the disc sideways.
  left = {key(0.0, {0.30f, 1.2f, 0.0f}, Interp::hold, 3)};
  EXPECT_EQ(sample(p, 0.5, skeleton).planted[0], -1);
  // A pole id the stage lacks (in memory only; files reject it).
  left = {key(0.0, {0.10f, 1.2f, 0.0f}, Interp::hold, 77)};
  EXPECT_EQ(sample(p, 0.5, skeleton).planted[0], -1);
}

TEST(SamplePoseJob, UnreachableGoalStretchesTowardItWithoutStretchingBones) {
  const Skeleton skeleton;
  Performance p = two_poles();
  // The pelvis 40 cm higher than the legs reach.
  p.timeline.track(TrackId::pelvis).keys = {key(0.0, {0.0f, 1.2f + 1.3f, 0.0f})};
  const PoseSample s = sample(p, 0.5, skeleton);
  expect_finite(s);
  expect_rigid_bones(s, skeleton);
  EXPECT_FALSE(s.ik[2].reached);
  EXPECT_GT(s.ik[2].shortfall, 0.3f);
}

TEST(SamplePoseJob, ManyKeysSampleLikeFew) {
  // Binary search must find the same segment in a 10 000-key track as in a short one.
  const Skeleton skeleton;
  Performance small, big;
  for (int i = 0; i < 10000; ++i) {
    const float z = 0.001f * static_cast<float>(i);
    big.timeline.track(TrackId::pelvis).keys.push_back(key(0.01 * i, {0.0f, 0.85f, z}));
  }
  const auto& keys = big.timeline.track(TrackId::pelvis).keys;
  small.timeline.track(TrackId::pelvis).keys = {keys[4321], keys[4322]};
  const PoseSample a = sample(big, 43.215, skeleton);
  const PoseSample b = sample(small, 43.215, skeleton);
  EXPECT_EQ(a.tracks[0].segment, 4321);
  EXPECT_EQ(joint_position(a, joint::pelvis), joint_position(b, joint::pelvis));
}

TEST(SamplePoseJob, SteppingPerformanceKeepsPlantedFeetOnTheirPoles) {
  const Skeleton skeleton;
  const Performance p = make_stepping_performance(12);
  ASSERT_EQ(p.timeline.track(TrackId::left_hand).keys.size(), 12u);
  const int frames = frame_count(p.timeline.duration(), 30.0);
  ASSERT_EQ(frames, 166);
  int planted_frames = 0;
  for (int f = 0; f < frames; ++f) {
    const PoseSample s = sample(p, f / 30.0, skeleton);
    expect_finite(s);
    for (const IkResult& r : s.ik) ASSERT_TRUE(r.reached) << "t = " << f / 30.0;
    for (size_t side = 0; side < 2; ++side) {
      if (s.planted[side] < 0) continue;
      ++planted_frames;
      const Pole* pole = p.find_pole(s.planted[side]);
      ASSERT_NE(pole, nullptr);
      EXPECT_LT(std::fabs(s.contacts[side].y - pole->height), 1e-3f);
    }
    // One foot rests at any time.
    EXPECT_TRUE(s.planted[0] >= 0 || s.planted[1] >= 0) << "t = " << f / 30.0;
  }
  EXPECT_GT(planted_frames, frames);
}

TEST(FindSegment, AgreesWithTheBinarySearch) {
  // The interpolating search must land where std::upper_bound does, however uneven the
  // key times: steady, bunched, geometric, and t anywhere (before, after, on keys, NaN).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> gap(0.0, 1.0);
  for (int shape = 0; shape < 3; ++shape) {
    std::vector<Key> keys(shape == 0 ? 10000 : 3000);
    double time = -5.0;
    for (size_t i = 0; i < keys.size(); ++i) {
      const double step = shape == 0 ? 0.5 : shape == 1 ? (i % 100 == 0 ? 50.0 : 1e-3 * gap(rng)) : 1e-6 * std::pow(1.01, i);
      time += step + 1e-9;
      keys[i].time = time;
    }
    const double t0 = keys.front().time, t1 = keys.back().time;
    std::uniform_real_distribution<double> at(t0 - 1.0, t1 + 1.0);
    std::vector<double> ts = {t0, t1, t0 - 1.0, t1 + 1.0, keys[keys.size() / 2].time, std::nan(""),
                              std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    for (int i = 0; i < 2000; ++i) ts.push_back(i % 5 == 0 ? keys[static_cast<size_t>(i) % keys.size()].time : at(rng));
    for (const double t : ts) {
      const auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double v, const Key& k) { return v < k.time; });
      ASSERT_EQ(find_segment(keys, t), static_cast<int>(it - keys.begin()) - 1) << "shape " << shape << ", t = " << t;
    }
  }
}

TEST(EvaluateTracks, SameValuesAsEachTrackAlone) {
  // The stepping tracks share key times and eases, so most of them reuse another's ease.
  const Performance p = make_stepping_performance(12);
  std::array<TrackValue, kTrackCount> values{};
  for (int f = 0; f < frame_count(p.timeline.duration(), 30.0); f += 7) {
    const double t = f / 30.0;
    evaluate_tracks(p.timeline, t, p.g, values);
    for (size_t i = 0; i < values.size(); ++i) {
      const TrackValue alone = evaluate_track(p.timeline.tracks[i].keys, t, p.g);
      EXPECT_EQ(values[i].position, alone.position) << "track " << i << ", t = " << t;
      EXPECT_EQ(values[i].yaw, alone.yaw);
      EXPECT_EQ(values[i].segment, alone.segment);
      EXPECT_EQ(values[i].fraction, alone.fraction);
    }
  }
}

TEST(SamplePoseJob, PlaybackSamplesLikeSeeks) {
  // Playback keeps state from frame to frame (segment hints); a seek starts afresh. Both
  // must give the same pose, bit for bit.
  const Skeleton skeleton;
  const Performance p = make_stepping_performance(12);
  PoseSample played;
  SamplePoseJob job{&p, &skeleton, 0.0, true, &played};
  for (int f = 0; f < frame_count(p.timeline.duration(), 30.0); ++f) {
    job.time = f / 30.0;
    ASSERT_TRUE(job.run());
    const PoseSample sought = sample(p, job.time, skeleton);
    for (size_t j = 0; j < played.model.size(); ++j) {
      ASSERT_EQ(played.model[j], sought.model[j]) << "joint " << j << ", t = " << job.time;
    }
    EXPECT_EQ(played.lion_head.translation, sought.lion_head.translation);
    EXPECT_EQ(played.contacts, sought.contacts);
    EXPECT_EQ(played.planted, sought.planted);
  }
}

TEST(FrameCount, CoversTheWholeLength) {
  EXPECT_EQ(frame_count(0.0, 30.0), 1);
  EXPECT_EQ(frame_count(1.0, 30.0), 31);
  EXPECT_EQ(frame_count(0.1, 30.0), 4);
  EXPECT_EQ(frame_count(1.01, 30.0), 31);
  EXPECT_EQ(frame_count(1.0, 0.0), 0);
  EXPECT_EQ(frame_count(-1.0, 30.0), 0);
  EXPECT_EQ(frame_count(1e12, 30.0), 0);
}

}  // namespace
}  // namespace meihua
