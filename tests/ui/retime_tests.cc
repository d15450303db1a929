// ui/commands.h retiming: drag keys, snapping, order, ripple, curve shape, undo/redo.
#include "ui/commands.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_model;
using test::times;

constexpr double kFrame = 1.0 / 30.0;

TEST(Retime, RefusedWithoutSelectionOrWithBadInput) {
  EditorModel m = make_test_model();
  KeyDrag drag;
  EXPECT_FALSE(begin_key_drag(m, drag, false));
  EXPECT_FALSE(m.status.empty());
  EXPECT_FALSE(drag_keys(m, drag, 0.1, false));  // empty drag
  m.selection.click({TrackId::pelvis, 1}, false);
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  EXPECT_FALSE(drag_keys(m, drag, std::nan(""), false));
  EXPECT_FALSE(m.history.can_undo());
}

TEST(Retime, DragSnapsToFramesAndUndoRedoRoundTrip) {
  EditorModel m = make_test_model();
  const auto before = times(m, TrackId::pelvis);
  m.selection.click({TrackId::pelvis, 1}, false);
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  ASSERT_TRUE(drag_keys(m, drag, 0.111, false));
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], 0.5 + 3 * kFrame, 1e-12);  // 0.611 -> frame 18
  EXPECT_TRUE(m.dirty());
  ASSERT_TRUE(drag_keys(m, drag, 0.111, true));  // modifier held: free
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], 0.611, 1e-12);
  end_drag(m);
  EXPECT_EQ(m.history.size(), 1u);  // one gesture, one entry
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(times(m, TrackId::pelvis), before);
  EXPECT_FALSE(m.dirty());
  ASSERT_TRUE(redo(m));
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], 0.611, 1e-12);
  EXPECT_FALSE(redo(m));
}

TEST(Retime, KeysKeepTheirOrder) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 1}, false);  // between 0.0 and 1.0
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  drag_keys(m, drag, 5.0, false);
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], 1.0 - kFrame, 1e-9);
  drag_keys(m, drag, -5.0, false);
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], kFrame, 1e-9);
  drag_keys(m, drag, -5.0, true);
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], 1e-3, 1e-9);
  // The first key cannot go before t = 0.
  m.selection.click({TrackId::pelvis, 0}, false);
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  drag_keys(m, drag, -1.0, false);
  EXPECT_DOUBLE_EQ(times(m, TrackId::pelvis)[0], 0.0);
}

TEST(Retime, SelectedKeysMoveTogetherAndStayOrdered) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 1}, false);
  m.selection.click({TrackId::pelvis, 2}, true);
  m.selection.click({TrackId::left_foot, 1}, true);
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  drag_keys(m, drag, 1.0, false);  // pelvis key 2 (1.0) stops a frame before 1.5
  const auto p = times(m, TrackId::pelvis);
  EXPECT_NEAR(p[2], 1.5 - kFrame, 1e-9);
  EXPECT_NEAR(p[1] - 0.5, p[2] - 1.0, 1e-9);  // rigid
  EXPECT_NEAR(times(m, TrackId::left_foot)[1], 1.5 - kFrame, 1e-9);
  for (size_t i = 1; i < p.size(); ++i) EXPECT_LT(p[i - 1], p[i]);
}

TEST(Retime, CurveKeepsItsShape) {
  EditorModel m = make_test_model();
  const auto keys_before = m.doc.timeline.track(TrackId::pelvis).keys;
  m.selection.click({TrackId::pelvis, 1}, false);
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  drag_keys(m, drag, 0.2, false);
  const auto& keys_after = m.doc.timeline.track(TrackId::pelvis).keys;
  for (double u = 0.05; u < 1.0; u += 0.1) {
    // Segment 0 was [0, 0.5] and is [0, 0.7]; segment 1 was [0.5, 1.0] and is [0.7, 1.0].
    const auto a0 = evaluate_track(keys_before, 0.5 * u, 9.81).position;
    const auto b0 = evaluate_track(keys_after, 0.7 * u, 9.81).position;
    const auto a1 = evaluate_track(keys_before, 0.5 + 0.5 * u, 9.81).position;
    const auto b1 = evaluate_track(keys_after, 0.7 + 0.3 * u, 9.81).position;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(a0[c], b0[c], 1e-6) << u;
      EXPECT_NEAR(a1[c], b1[c], 1e-6) << u;
    }
  }
  EXPECT_EQ(keys_after[1].ease.x1, keys_before[1].ease.x1);  // handles are fractions: unchanged
}

TEST(Retime, RippleMovesEveryLaterKeyAndTheJump) {
  EditorModel m = make_test_model();
  const auto pelvis = times(m, TrackId::pelvis);
  const auto foot = times(m, TrackId::left_foot);
  m.selection.click({TrackId::pelvis, 1}, false);  // 0.5
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, true));
  drag_keys(m, drag, 10 * kFrame, false);
  const auto p = times(m, TrackId::pelvis);
  const auto f = times(m, TrackId::left_foot);
  EXPECT_DOUBLE_EQ(p[0], pelvis[0]);
  for (size_t i = 1; i < p.size(); ++i) EXPECT_NEAR(p[i], pelvis[i] + 10 * kFrame, 1e-9);
  EXPECT_DOUBLE_EQ(f[0], foot[0]);
  for (size_t i = 1; i < f.size(); ++i) EXPECT_NEAR(f[i], foot[i] + 10 * kFrame, 1e-9);
  const JumpSpan& s = m.doc.timeline.jumps[0];
  EXPECT_NEAR(s.takeoff, 1.5 + 10 * kFrame, 1e-9);
  EXPECT_NEAR(s.recover_end, 2.5 + 10 * kFrame, 1e-9);
  // Backwards, ripple is bounded by the key before the dragged one only.
  drag_keys(m, drag, -1.0, false);
  EXPECT_NEAR(times(m, TrackId::pelvis)[1], kFrame, 1e-9);
  EXPECT_NEAR(times(m, TrackId::left_foot)[1], 1.0 - 0.5 + kFrame, 1e-9);
  undo(m);
  EXPECT_EQ(times(m, TrackId::pelvis), pelvis);
  EXPECT_EQ(times(m, TrackId::left_foot), foot);
  EXPECT_DOUBLE_EQ(m.doc.timeline.jumps[0].takeoff, 1.5);
}

TEST(Retime, JumpSpanFollowsTheKeyAtItsTakeoff) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 3}, false);  // 1.5, the takeoff
  m.selection.click({TrackId::left_foot, 2}, true);
  KeyDrag drag;
  ASSERT_TRUE(begin_key_drag(m, drag, false));
  drag_keys(m, drag, -3 * kFrame, false);
  EXPECT_NEAR(m.doc.timeline.jumps[0].takeoff, 1.5 - 3 * kFrame, 1e-9);
  EXPECT_DOUBLE_EQ(m.doc.timeline.jumps[0].landing, 2.0);
}

TEST(Retime, SetKeyTimeIsOneUndoableEdit) {
  EditorModel m = make_test_model();
  ASSERT_TRUE(set_key_time(m, {TrackId::left_foot, 1}, 0.8, false));
  EXPECT_NEAR(times(m, TrackId::left_foot)[1], 0.8, 1e-12);
  ASSERT_TRUE(set_key_time(m, {TrackId::left_foot, 1}, 0.9, false));
  EXPECT_EQ(m.history.size(), 2u);
  undo(m);
  EXPECT_NEAR(times(m, TrackId::left_foot)[1], 0.8, 1e-12);
  EXPECT_FALSE(set_key_time(m, {TrackId::left_foot, 99}, 0.8, false));
}

}  // namespace
}  // namespace meihua::ui
