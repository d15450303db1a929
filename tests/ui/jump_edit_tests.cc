// ui/commands.h jumps: status numbers (docs/design.md §6), V0/arc/g edits retime the flight,
// unreachable jumps are flagged with the least V0, undo/redo.
#include "ui/commands.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

#include <cmath>

namespace meihua::ui {
namespace {

using test::make_test_model;
using test::times;

TEST(JumpStatus, LevelJumpMatchesTheThesisFormulas) {
  Performance doc = test::make_test_performance();
  doc.poles[2].height = 1.5f;  // level with pole 1
  doc.timeline.track(TrackId::pelvis).keys[4].position.y = 2.3f;  // lands as high as it took off
  const JumpStatus s = compute_jump_status(doc, doc.timeline.jumps[0]);
  ASSERT_TRUE(s.reachable) << s.problem;
  const double g = 9.81, v = 4.5, R = 1.2;
  EXPECT_NEAR(s.distance, R, 1e-6);
  EXPECT_NEAR(v * v * std::sin(2.0 * s.theta) / g, R, 1e-5);  // R = V0² sin 2θ / g
  EXPECT_LT(s.theta, 0.25 * M_PI);                             // the low root
  EXPECT_NEAR(s.apex, v * v * std::pow(std::sin(s.theta), 2) / (2 * g), 1e-9);
  EXPECT_NEAR(s.flight_time, R / (v * std::cos(s.theta)), 1e-6);  // poles are float
  EXPECT_NEAR(s.least_v0, std::sqrt(g * R), 1e-5);
  doc.routine[1].jump.high_arc = true;
  const JumpStatus h = compute_jump_status(doc, doc.timeline.jumps[0]);
  EXPECT_GT(h.theta, 0.25 * M_PI);
  EXPECT_NEAR(h.theta + s.theta, 0.5 * M_PI, 1e-6);  // complementary roots
  EXPECT_GT(h.flight_time, s.flight_time);
}

TEST(JumpStatus, RisingJumpLandsOnTheHigherPole) {
  const Performance doc = test::make_test_performance();
  const JumpStatus s = compute_jump_status(doc, doc.timeline.jumps[0]);
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(s.rise, 0.3, 1e-6);
  // The projectile is at (R, Δh) after the flight time.
  const double vx = s.v0 * std::cos(s.theta), vy = s.v0 * std::sin(s.theta), T = s.flight_time;
  EXPECT_NEAR(vx * T, s.distance, 1e-6);
  EXPECT_NEAR(vy * T - 0.5 * 9.81 * T * T, s.rise, 1e-6);
  EXPECT_NEAR(s.least_v0 * s.least_v0, 9.81 * (0.3 + std::sqrt(1.44 + 0.09)), 1e-4);
}

TEST(JumpStatus, MissingRoutineItemOrPoleIsAProblemNotACrash) {
  Performance doc = test::make_test_performance();
  doc.timeline.jumps[0].to_pole = 77;
  EXPECT_FALSE(compute_jump_status(doc, doc.timeline.jumps[0]).problem.empty());
  doc.timeline.jumps[0].to_pole = 2;
  doc.timeline.jumps[0].routine_index = 9;
  EXPECT_FALSE(compute_jump_status(doc, doc.timeline.jumps[0]).reachable);
}

TEST(SetJump, RetimesTheFlightAndShiftsWhatFollows) {
  EditorModel m = make_test_model();
  const auto pelvis = times(m, TrackId::pelvis);
  ASSERT_TRUE(set_jump(m, 0, {5.0f, false}));
  const JumpStatus& s = m.jumps[0];
  ASSERT_TRUE(s.reachable);
  EXPECT_FLOAT_EQ(m.doc.routine[1].jump.v0, 5.0f);
  const double T = s.flight_time;
  const JumpSpan& span = m.doc.timeline.jumps[0];
  EXPECT_DOUBLE_EQ(span.takeoff, 1.5);
  EXPECT_NEAR(span.landing, 1.5 + T, 1e-9);
  EXPECT_NEAR(span.recover_end, 2.5 + (T - 0.5), 1e-9);
  const auto p = times(m, TrackId::pelvis);
  for (int i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(p[static_cast<size_t>(i)], pelvis[static_cast<size_t>(i)]);
  EXPECT_NEAR(p[4], 1.5 + T, 1e-9);
  EXPECT_NEAR(p[5], 2.5 + T - 0.5, 1e-9);
  EXPECT_NEAR(times(m, TrackId::left_foot)[3], 1.5 + T, 1e-9);
  // The high arc flies longer.
  ASSERT_TRUE(set_jump(m, 0, {5.0f, true}));
  EXPECT_GT(m.doc.timeline.jumps[0].landing - 1.5, T + 0.1);
  undo(m);
  undo(m);
  EXPECT_EQ(times(m, TrackId::pelvis), pelvis);
  EXPECT_FLOAT_EQ(m.doc.routine[1].jump.v0, 4.5f);
  redo(m);
  EXPECT_NEAR(m.doc.timeline.jumps[0].landing, 1.5 + T, 1e-9);
}

TEST(SetJump, KeysInsideTheFlightScaleWithIt) {
  EditorModel m = make_test_model();
  ASSERT_TRUE(insert_key(m, TrackId::pelvis, 1.75, true));  // mid-flight, off frame (a split parabola)
  ASSERT_TRUE(insert_key(m, TrackId::left_foot, 1.75, true));
  const glm::vec3 foot_offset = m.doc.timeline.track(TrackId::left_foot).keys[3].position -
                                m.doc.timeline.track(TrackId::pelvis).keys[4].position;
  ASSERT_TRUE(set_jump(m, 0, {4.5f, true}));
  const double T = m.jumps[0].flight_time;
  const auto& pelvis = m.doc.timeline.track(TrackId::pelvis).keys;
  EXPECT_NEAR(pelvis[4].time, 1.5 + 0.5 * T, 1e-9);
  // The mid-flight key lies on the new projectile path: the flight is still one parabola.
  const std::vector<Key> path{pelvis[3], pelvis[5]};
  for (double t = 1.5; t <= 1.5 + T; t += T / 16) {
    const glm::vec3 a = evaluate_track(pelvis, t, 9.81).position, b = evaluate_track(path, t, 9.81).position;
    EXPECT_NEAR(a.y, b.y, 1e-4) << t;
    EXPECT_NEAR(a.x, b.x, 1e-4) << t;
  }
  // The foot keeps its offset from the pelvis at that key.
  const glm::vec3 offset = m.doc.timeline.track(TrackId::left_foot).keys[3].position - pelvis[4].position;
  EXPECT_NEAR(offset.y, foot_offset.y, 1e-5);
  EXPECT_NEAR(offset.x, foot_offset.x, 1e-5);
}

TEST(SetJump, UnreachableIsFlaggedAndNothingMoves) {
  EditorModel m = make_test_model();
  const auto pelvis = times(m, TrackId::pelvis);
  ASSERT_TRUE(set_jump(m, 0, {2.0f, false}));  // kept, flagged
  const JumpStatus& s = m.jumps[0];
  EXPECT_FALSE(s.reachable);
  EXPECT_NEAR(s.least_v0, std::sqrt(9.81 * (0.3 + std::sqrt(1.44 + 0.09))), 1e-5);
  EXPECT_NE(s.problem.find("least"), std::string::npos);
  EXPECT_NE(m.status.find("least"), std::string::npos);
  EXPECT_EQ(times(m, TrackId::pelvis), pelvis);
  EXPECT_FLOAT_EQ(m.doc.routine[1].jump.v0, 2.0f);
  // Back to a reachable speed: retimed from wherever the flight was.
  ASSERT_TRUE(set_jump(m, 0, {4.0f, false}));
  EXPECT_TRUE(m.jumps[0].reachable);
  EXPECT_NEAR(m.doc.timeline.jumps[0].landing, 1.5 + m.jumps[0].flight_time, 1e-9);
}

TEST(SetJump, RefusesBadInput) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(set_jump(m, 1, {4.0f, false}));
  EXPECT_FALSE(set_jump(m, -1, {4.0f, false}));
  EXPECT_FALSE(set_jump(m, 0, {0.0f, false}));
  EXPECT_FALSE(set_jump(m, 0, {std::nanf(""), false}));
  EXPECT_FALSE(m.history.can_undo());
}

TEST(SetJump, SliderDragIsOneUndoEntry) {
  EditorModel m = make_test_model();
  for (float v = 4.6f; v < 5.5f; v += 0.1f) ASSERT_TRUE(set_jump(m, 0, {v, false}, 99));
  EXPECT_EQ(m.history.size(), 1u);
  EXPECT_NEAR(m.doc.timeline.jumps[0].landing, 1.5 + m.jumps[0].flight_time, 1e-9);
  undo(m);
  EXPECT_DOUBLE_EQ(m.doc.timeline.jumps[0].landing, 2.0);
}

TEST(SetGravity, RetimesEveryJump) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(set_gravity(m, 0.0));
  EXPECT_FALSE(set_gravity(m, -1.0));
  const double earth = m.jumps[0].flight_time;
  ASSERT_TRUE(set_gravity(m, 1.62));  // the Moon: the low arc flies flatter and shorter
  EXPECT_DOUBLE_EQ(m.doc.g, 1.62);
  ASSERT_TRUE(m.jumps[0].reachable);
  EXPECT_NEAR(m.doc.timeline.jumps[0].landing, 1.5 + m.jumps[0].flight_time, 1e-9);
  EXPECT_LT(m.jumps[0].flight_time, earth);
  undo(m);
  EXPECT_DOUBLE_EQ(m.doc.g, 9.81);
  EXPECT_DOUBLE_EQ(m.doc.timeline.jumps[0].landing, 2.0);
}

}  // namespace
}  // namespace meihua::ui
