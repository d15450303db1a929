// ui/scene_frame.h: what the viewport shows follows the editor state.
#include "ui/scene_frame.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_model;

TEST(SceneFrame, ValidityAndContents) {
  EditorModel m = make_test_model();
  const Skeleton skeleton;
  render::SceneFrame frame;
  SceneFrameJob job;
  EXPECT_FALSE(job.run());
  job.model = &m;
  EXPECT_FALSE(job.run());
  job.skeleton = &skeleton;
  EXPECT_FALSE(job.run());
  job.output = &frame;
  ASSERT_TRUE(job.run());
  EXPECT_EQ(frame.poles.size(), 3u);
  EXPECT_EQ(frame.joint_model.size(), static_cast<size_t>(kJointCount));
  ASSERT_EQ(frame.arcs.size(), 1u);
  EXPECT_FALSE(frame.highlight.has_value());
}

TEST(SceneFrame, ArcRunsFromTakeoffToLandingAndFollowsV0) {
  EditorModel m = make_test_model();
  const auto arc = jump_arc(m, 0, 16);
  ASSERT_EQ(arc.size(), 17u);
  const auto& pelvis = m.doc.timeline.track(TrackId::pelvis).keys;
  EXPECT_NEAR(arc.front().x, pelvis[3].position.x, 1e-5);
  EXPECT_NEAR(arc.back().y, pelvis[4].position.y, 1e-5);
  float apex_before = -1e9f;
  for (const auto& p : arc) apex_before = std::max(apex_before, p.y);
  ASSERT_TRUE(set_jump(m, 0, {4.5f, true}));  // the high arc flies higher
  float apex_after = -1e9f;
  for (const auto& p : jump_arc(m, 0, 16)) apex_after = std::max(apex_after, p.y);
  EXPECT_GT(apex_after, apex_before + 0.2f);
  EXPECT_NEAR(apex_after - pelvis[3].position.y, m.jumps[0].apex, 0.02);  // H of the status
  EXPECT_TRUE(jump_arc(m, 5).empty());
}

TEST(SceneFrame, UnreachableAndSelectedArcsAreColoured) {
  EditorModel m = make_test_model();
  const Skeleton skeleton;
  render::SceneFrame frame;
  SceneFrameJob job{&m, &skeleton, {}, &frame, nullptr};
  m.selection.jump = 0;
  ASSERT_TRUE(job.run());
  EXPECT_EQ(frame.arcs[0].color, kArcSelected);
  set_jump(m, 0, {1.0f, false});
  ASSERT_TRUE(job.run());
  EXPECT_EQ(frame.arcs[0].color, kArcUnreachable);
}

TEST(SceneFrame, HighlightsTheSelectedKeysEffector) {
  EditorModel m = make_test_model();
  const Skeleton skeleton;
  render::SceneFrame frame;
  PoseSample pose;
  SceneFrameJob job{&m, &skeleton, {}, &frame, &pose};
  m.selection.click({TrackId::left_foot, 3}, false);
  ASSERT_TRUE(job.run());
  ASSERT_TRUE(frame.highlight.has_value());
  EXPECT_FLOAT_EQ(frame.highlight->x, 2.4f);
  EXPECT_FLOAT_EQ(frame.highlight->y, 1.8f);
  // A hand key is in the pelvis heading frame at its time.
  ASSERT_TRUE(insert_key(m, TrackId::left_hand, 0.5, false));
  const auto p = key_effector(m, {TrackId::left_hand, 0}, &pose);
  ASSERT_TRUE(p.has_value());
  const glm::vec3 hand = m.doc.timeline.track(TrackId::left_hand).keys[0].position;
  EXPECT_NEAR(p->x, 0.6f + hand.x, 1e-5);  // pelvis at (0.6, 2.3, 0), yaw 0
  EXPECT_NEAR(p->y, 2.3f + hand.y, 1e-5);
  // Swivel keys mark the limb's middle joint of the sampled pose.
  ASSERT_TRUE(insert_key(m, TrackId::left_leg_swivel, 0.5, false));
  const auto knee = key_effector(m, {TrackId::left_leg_swivel, 0}, &pose);
  ASSERT_TRUE(knee.has_value());
  EXPECT_FLOAT_EQ(knee->y, pose.model[joint::left_knee][3].y);
  EXPECT_FALSE(key_effector(m, {TrackId::left_leg_swivel, 0}, nullptr).has_value());
  EXPECT_FALSE(key_effector(m, {TrackId::left_foot, 99}, &pose).has_value());
}

}  // namespace
}  // namespace meihua::ui
