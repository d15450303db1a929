// ui/commands.h: insert, delete, copy, paste and numeric values of keys, with undo/redo.
#include "ui/commands.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_model;
using test::times;

constexpr double kFrame = 1.0 / 30.0;

void expect_near(const glm::vec3& a, const glm::vec3& b, float tol) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

TEST(InsertKey, HoldsTheCurrentValueAndSelectsIt) {
  EditorModel m = make_test_model();
  const auto& before = m.doc.timeline.track(TrackId::pelvis).keys;
  const glm::vec3 value = evaluate_track(before, 0.7, m.doc.g).position;
  ASSERT_TRUE(insert_key(m, TrackId::pelvis, 0.71, false));  // snaps to 0.7 (frame 21)
  const auto& keys = m.doc.timeline.track(TrackId::pelvis).keys;
  ASSERT_EQ(keys.size(), 7u);
  EXPECT_NEAR(keys[2].time, 0.7, 1e-12);
  EXPECT_EQ(keys[2].poser, Poser::manual);
  expect_near(keys[2].position, value, 1e-6f);
  EXPECT_EQ(m.selection.keys.size(), 1u);
  EXPECT_EQ(m.selection.active, (KeyRef{TrackId::pelvis, 2}));
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.timeline.track(TrackId::pelvis).keys.size(), 6u);
  EXPECT_TRUE(m.selection.keys.empty() || m.selection.active->index < 6);
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(m.doc.timeline.track(TrackId::pelvis).keys.size(), 7u);
}

TEST(InsertKey, SplittingAFlightKeepsTheParabola) {
  EditorModel m = make_test_model();
  const auto before = m.doc.timeline.track(TrackId::pelvis).keys;
  ASSERT_TRUE(insert_key(m, TrackId::pelvis, 1.7, false));
  const auto& after = m.doc.timeline.track(TrackId::pelvis).keys;
  EXPECT_EQ(after[4].interp, Interp::ballistic);
  for (double t = 1.5; t <= 2.0; t += 0.05) expect_near(evaluate_track(after, t, 9.81).position, evaluate_track(before, t, 9.81).position, 1e-5f);
}

TEST(InsertKey, RefusedOnAnExistingFrameOrBadInput) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(insert_key(m, TrackId::pelvis, 0.5 + 0.3 * kFrame, true));
  EXPECT_FALSE(insert_key(m, TrackId::pelvis, std::nan(""), false));
  EXPECT_FALSE(insert_key(m, TrackId::kCount, 1.0, false));
  EXPECT_FALSE(m.history.can_undo());
  // An empty track takes a first key at the default value.
  ASSERT_TRUE(insert_key(m, TrackId::left_arm_swivel, 1.0, false));
  EXPECT_EQ(m.doc.timeline.track(TrackId::left_arm_swivel).keys.size(), 1u);
}

TEST(DeleteKeys, RemovesTheSelectionAndUndoBringsItBack) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(delete_selected(m));
  m.selection.click({TrackId::pelvis, 1}, false);
  m.selection.click({TrackId::pelvis, 4}, true);
  m.selection.click({TrackId::left_foot, 0}, true);
  const auto pelvis = times(m, TrackId::pelvis);
  ASSERT_TRUE(delete_selected(m));
  EXPECT_EQ(times(m, TrackId::pelvis), (std::vector<double>{0.0, 1.0, 1.5, 2.5}));
  EXPECT_EQ(times(m, TrackId::left_foot).size(), 4u);
  EXPECT_TRUE(m.selection.keys.empty());
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(times(m, TrackId::pelvis), pelvis);
  EXPECT_EQ(times(m, TrackId::left_foot).size(), 5u);
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(times(m, TrackId::pelvis).size(), 4u);
}

TEST(CopyPaste, PastesRelativeTimesAndReplacesKeysOnTheSameFrame) {
  EditorModel m = make_test_model();
  EXPECT_FALSE(copy_selected(m));
  EXPECT_FALSE(paste(m, 1.0));
  m.selection.click({TrackId::pelvis, 0}, false);  // 0.0
  m.selection.click({TrackId::pelvis, 1}, true);   // 0.5
  ASSERT_TRUE(copy_selected(m));
  EXPECT_EQ(m.clipboard.keys.size(), 2u);
  EXPECT_FALSE(m.history.can_undo());  // copying is not an edit
  ASSERT_TRUE(paste(m, 2.5 + 0.2 * kFrame));  // snaps to 2.5: replaces the key there
  const auto& keys = m.doc.timeline.track(TrackId::pelvis).keys;
  EXPECT_EQ(times(m, TrackId::pelvis), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0}));
  expect_near(keys[5].position, keys[0].position, 0.0f);
  expect_near(keys[6].position, keys[1].position, 0.0f);
  EXPECT_EQ(m.selection.keys.size(), 2u);
  EXPECT_TRUE(m.selection.contains({TrackId::pelvis, 5}));
  EXPECT_TRUE(m.selection.contains({TrackId::pelvis, 6}));
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(times(m, TrackId::pelvis), (std::vector<double>{0.0, 0.5, 1.0, 1.5, 2.0, 2.5}));
  EXPECT_FLOAT_EQ(m.doc.timeline.track(TrackId::pelvis).keys[5].position.y, 2.7f);
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(m.doc.timeline.track(TrackId::pelvis).keys.size(), 7u);
}

TEST(SetKeyValue, SetsExactlyAndMergesASliderDrag) {
  EditorModel m = make_test_model();
  const KeyRef k{TrackId::left_foot, 1};
  EXPECT_FALSE(set_key_value(m, k, {std::nanf(""), 0.0f, 0.0f}, 0.0f));
  EXPECT_FALSE(set_key_value(m, {TrackId::left_foot, 42}, {}, 0.0f));
  ASSERT_TRUE(set_key_value(m, k, {1.0f, 2.0f, 3.0f}, 0.5f, 11));
  ASSERT_TRUE(set_key_value(m, k, {1.5f, 2.0f, 3.0f}, 0.5f, 11));
  EXPECT_EQ(m.history.size(), 1u);
  const Key& key = m.doc.timeline.track(TrackId::left_foot).keys[1];
  EXPECT_FLOAT_EQ(key.position.x, 1.5f);
  EXPECT_FLOAT_EQ(key.yaw, 0.5f);
  undo(m);
  EXPECT_FLOAT_EQ(m.doc.timeline.track(TrackId::left_foot).keys[1].position.x, 1.2f);
  redo(m);
  EXPECT_FLOAT_EQ(m.doc.timeline.track(TrackId::left_foot).keys[1].position.x, 1.5f);
}

}  // namespace
}  // namespace meihua::ui
