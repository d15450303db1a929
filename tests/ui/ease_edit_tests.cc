// ui/commands.h: easing presets, exact ease values and dragging Bezier handles.
#include "ui/commands.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_model;

const Key& key(const EditorModel& m, TrackId t, int i) { return m.doc.timeline.track(t).keys[static_cast<size_t>(i)]; }

TEST(Presets, SetTheSegmentAfterEachSelectedKey) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(apply_preset(m, EasePreset::linear));
  m.selection.click({TrackId::pelvis, 0}, false);
  m.selection.click({TrackId::pelvis, 1}, true);
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_in));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.h1(), Ease::ease_in().h1());
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 1).ease.h2(), Ease::ease_in().h2());
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_out));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x2, Ease::ease_out().x2);
  ASSERT_TRUE(apply_preset(m, EasePreset::linear));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 0.0f);
  ASSERT_TRUE(apply_preset(m, EasePreset::hold));
  EXPECT_EQ(key(m, TrackId::pelvis, 1).interp, Interp::hold);
  EXPECT_FALSE(apply_preset(m, EasePreset::hold));  // already: nothing recorded
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_in_out));
  EXPECT_EQ(key(m, TrackId::pelvis, 1).interp, Interp::bezier);
  EXPECT_EQ(m.history.size(), 5u);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(undo(m));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, Ease::ease_in_out().x1);
  EXPECT_EQ(key(m, TrackId::pelvis, 1).interp, Interp::bezier);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(redo(m));
  EXPECT_EQ(key(m, TrackId::pelvis, 1).interp, Interp::bezier);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 1).ease.x1, Ease::ease_in_out().x1);
}

TEST(Presets, LeaveJumpFlightsAlone) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 3}, false);  // ballistic
  EXPECT_FALSE(apply_preset(m, EasePreset::linear));
  m.selection.click({TrackId::pelvis, 2}, true);
  ASSERT_TRUE(apply_preset(m, EasePreset::hold));
  EXPECT_EQ(key(m, TrackId::pelvis, 3).interp, Interp::ballistic);
  EXPECT_EQ(key(m, TrackId::pelvis, 2).interp, Interp::hold);
}

TEST(SetEase, ValidatesAndRoundTrips) {
  EditorModel m = make_test_model();
  const KeyRef k{TrackId::pelvis, 1};
  EXPECT_FALSE(set_ease(m, k, {1.5f, 0.0f, 1.0f, 1.0f}));
  EXPECT_FALSE(set_ease(m, k, {0.5f, std::nanf(""), 1.0f, 1.0f}));
  EXPECT_FALSE(set_ease(m, {TrackId::pelvis, 3}, Ease::linear()));  // a flight
  EXPECT_FALSE(set_ease(m, {TrackId::pelvis, 30}, Ease::linear()));
  ASSERT_TRUE(set_ease(m, k, {0.2f, 0.3f, 0.6f, 1.2f}));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 1).ease.y2, 1.2f);
  undo(m);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 1).ease.y2, 1.0f);
}

TEST(HandleDrag, MovesFromTheOriginalWithOptionalAxisLock) {
  EditorModel m = make_test_model();
  HandleDrag drag;
  EXPECT_FALSE(begin_handle_drag(m, drag, {TrackId::pelvis, 5}, 1));  // last key
  EXPECT_FALSE(begin_handle_drag(m, drag, {TrackId::pelvis, 3}, 1));  // flight
  EXPECT_FALSE(begin_handle_drag(m, drag, {TrackId::pelvis, 0}, 3));
  ASSERT_TRUE(begin_handle_drag(m, drag, {TrackId::pelvis, 0}, 1));
  EXPECT_FLOAT_EQ(drag.original.x, 0.42f);
  ASSERT_TRUE(drag_handle(m, drag, {0.1f, 0.05f}, false));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 0.52f);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.y1, 0.05f);
  ASSERT_TRUE(drag_handle(m, drag, {0.1f, 0.05f}, true));  // shift: x only
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 0.52f);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.y1, 0.0f);
  ASSERT_TRUE(drag_handle(m, drag, {0.01f, 0.3f}, true));  // shift: y only
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 0.42f);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.y1, 0.3f);
  ASSERT_TRUE(drag_handle(m, drag, {2.0f, 0.0f}, false));  // x clamps into [0, 1]
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 1.0f);
  EXPECT_FALSE(drag_handle(m, drag, {std::nanf(""), 0.0f}, false));
  end_drag(m);
  EXPECT_EQ(m.history.size(), 1u);
  undo(m);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 0.42f);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.y1, 0.0f);
  redo(m);
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 0).ease.x1, 1.0f);
  // The second handle.
  ASSERT_TRUE(begin_handle_drag(m, drag, {TrackId::pelvis, 1}, 2));
  ASSERT_TRUE(drag_handle(m, drag, {-0.2f, 0.0f}, false));
  EXPECT_FLOAT_EQ(key(m, TrackId::pelvis, 1).ease.x2, 0.38f);
  // A hold key has no handles until it gets a preset.
  m.selection.click({TrackId::pelvis, 2}, false);
  apply_preset(m, EasePreset::hold);
  EXPECT_FALSE(begin_handle_drag(m, drag, {TrackId::pelvis, 2}, 1));
}

}  // namespace
}  // namespace meihua::ui
