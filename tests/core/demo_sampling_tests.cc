// The built-in demo sampled at its fps over its whole length (docs/design.md §5.6): planted feet stay
// on their pole tops, bones never stretch, nothing is NaN, nothing jumps between frames;
// and the demo survives the performance file unchanged.
#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/anim/sampler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace meihua {
namespace {

// Speed no part of the body reaches in the demo: the fastest real motion is a jump's
// flight (launch speeds of 4-6 m/s, the feet and knees adding their tuck on top) and the
// foot's swing in a step; 7.5 m/s is 0.25 m a frame at 30 fps. A pop - a knee or elbow
// flipping to the other side of its swivel circle, a key found in the wrong segment -
// moves a joint by 0.3-0.5 m in one frame, so this bound separates motion from glitches.
constexpr double kMaxJointSpeed = 7.5;  // m/s
// The lion head turns with the hands and the body; the demo's quick turn swings the body
// 60 degrees in 0.3 s, peaking near 6 rad/s. A glitch (the head frame flipping when the
// hands cross, or the chest flipping) turns it by about pi in one frame.
constexpr double kMaxHeadTurnRate = 12.0;  // rad/s
constexpr float kPlantedTolerance = 1e-3f;  // metres

class DemoSampling : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { demo_ = new Performance(make_demo_performance()); }
  static void TearDownTestSuite() {
    delete demo_;
    demo_ = nullptr;
  }
  static Performance* demo_;
};
Performance* DemoSampling::demo_ = nullptr;

glm::vec3 joint_position(const PoseSample& s, int j) { return glm::vec3(s.model[static_cast<size_t>(j)][3]); }

TEST_F(DemoSampling, EveryFrameIsClean) {
  const Performance& demo = *demo_;
  const Skeleton skeleton;
  ASSERT_GT(demo.timeline.key_count(), 0u);
  ASSERT_GE(demo.timeline.duration(), 30.0);
  const int frames = frame_count(demo.timeline.duration(), demo.fps);
  const double max_step = kMaxJointSpeed / demo.fps;
  const double max_turn = kMaxHeadTurnRate / demo.fps;

  PoseSample s, prev;
  SamplePoseJob job{&demo, &skeleton, 0.0, true, &s};
  int planted_feet = 0, airborne_frames = 0;
  double worst_plant = 0.0, worst_bone = 0.0, worst_step = 0.0, worst_turn = 0.0;
  for (int f = 0; f < frames; ++f) {
    job.time = f / demo.fps;
    ASSERT_TRUE(job.run());
    const double t = job.time;
    for (int j = 0; j < kJointCount; ++j) {
      const glm::mat4& m = s.model[static_cast<size_t>(j)];
      for (int c = 0; c < 4; ++c) {
        ASSERT_TRUE(is_finite(glm::vec3(m[c])) && std::isfinite(m[c][3])) << "NaN at t = " << t << " in " << joint_name(j);
      }
    }
    ASSERT_TRUE(is_finite(s.lion_head.translation) && is_finite(s.lion_head.rotation)) << t;

    // Every goal the demo sets is reachable, so bones hold their bind lengths exactly.
    for (size_t l = 0; l < kLimbs.size(); ++l) {
      ASSERT_TRUE(s.ik[l].reached) << limb_name(kLimbs[l]) << " short by " << s.ik[l].shortfall << " m at t = " << t;
    }
    for (int j = 1; j < kJointCount; ++j) {
      const int parent = skeleton.parents()[static_cast<size_t>(j)];
      const double err = std::fabs(glm::length(joint_position(s, j) - joint_position(s, parent)) - skeleton.bone_length(j));
      worst_bone = std::max(worst_bone, err);
      ASSERT_LT(err, 1e-5) << joint_name(j) << " at t = " << t;
    }

    // Planted feet stand on their pole's top disc.
    for (size_t side = 0; side < 2; ++side) {
      if (s.planted[side] < 0) continue;
      ++planted_feet;
      const Pole* pole = demo.find_pole(s.planted[side]);
      ASSERT_NE(pole, nullptr);
      const glm::vec3 c = s.contacts[side];
      const float above = std::fabs(c.y - pole->height);
      const float outside = std::max(0.0f, glm::length(glm::vec2(c.x, c.z) - pole->ground) - pole->radius);
      worst_plant = std::max<double>(worst_plant, std::max(above, outside));
      ASSERT_LE(above, kPlantedTolerance) << (side ? "right" : "left") << " foot on pole " << pole->id << " at t = " << t;
      ASSERT_LE(outside, kPlantedTolerance) << (side ? "right" : "left") << " foot off pole " << pole->id << " at t = " << t;
    }
    if (s.planted[0] < 0 && s.planted[1] < 0) ++airborne_frames;

    if (f > 0) {
      for (int j = 0; j < kJointCount; ++j) {
        const double step = glm::length(joint_position(s, j) - joint_position(prev, j));
        worst_step = std::max(worst_step, step);
        ASSERT_LT(step, max_step) << joint_name(j) << " jumps " << step << " m between t = " << t - 1.0 / demo.fps
                                  << " and " << t;
      }
      const double turn = 2.0 * std::acos(std::min(1.0f, std::fabs(glm::dot(s.lion_head.rotation, prev.lion_head.rotation))));
      worst_turn = std::max(worst_turn, turn);
      ASSERT_LT(turn, max_turn) << "lion head turns " << turn << " rad at t = " << t;
      ASSERT_LT(glm::length(s.lion_head.translation - prev.lion_head.translation), max_step) << t;
    }
    prev = s;
  }
  // The demo stands on poles most of the time and leaves them in its jumps.
  EXPECT_GT(planted_feet, frames);
  EXPECT_GT(airborne_frames, 0);
  std::printf("demo: %d frames at %g fps; worst planted %.2e m, bone %.2e m, step %.3f m/frame, head turn %.3f rad/frame; "
              "%d frames airborne\n",
              frames, demo.fps, worst_plant, worst_bone, worst_step, worst_turn, airborne_frames);
}

TEST_F(DemoSampling, SurvivesTheFileByteForByte) {
  const Performance& demo = *demo_;
  ASSERT_TRUE(check_performance(demo).empty()) << check_performance(demo).front().to_string();
  const std::string text = performance_to_json(demo);
  const PerformanceLoadResult loaded = parse_performance(text, "demo.json");
  ASSERT_TRUE(loaded.ok()) << loaded.errors.front().to_string();
  EXPECT_EQ(performance_to_json(*loaded.performance), text);
  // And it samples to the same pose.
  const Skeleton skeleton;
  for (double t : {0.0, 7.25, 13.4, 25.0, demo.timeline.duration()}) {
    PoseSample a, b;
    SamplePoseJob{&demo, &skeleton, t, true, &a}.run();
    SamplePoseJob{&*loaded.performance, &skeleton, t, true, &b}.run();
    for (int j = 0; j < kJointCount; ++j) ASSERT_EQ(joint_position(a, j), joint_position(b, j)) << t;
    EXPECT_EQ(a.planted, b.planted);
  }
}

}  // namespace
}  // namespace meihua
