// ui/history.h: recording, undo, redo, merging of edits.
#include "ui/history.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_performance;

bool set_first_pelvis_time(Performance& doc, double t) {
  doc.timeline.track(TrackId::pelvis).keys[0].time = t;
  return true;
}

TEST(History, StartsEmptyAtRevisionZero) {
  History h;
  EXPECT_FALSE(h.can_undo());
  EXPECT_FALSE(h.can_redo());
  EXPECT_EQ(h.revision(), 0u);
  EXPECT_EQ(h.undo_label(), "");
  Performance doc = make_test_performance();
  EXPECT_FALSE(h.undo(doc));
  EXPECT_FALSE(h.redo(doc));
}

TEST(History, UndoRedoRoundTrip) {
  Performance doc = make_test_performance();
  History h;
  ASSERT_TRUE(h.perform(doc, "move", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.25); }));
  EXPECT_EQ(h.undo_label(), "move");
  const uint64_t after = h.revision();
  EXPECT_NE(after, 0u);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.25);
  ASSERT_TRUE(h.undo(doc));
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.0);
  EXPECT_EQ(h.revision(), 0u);
  EXPECT_EQ(h.redo_label(), "move");
  ASSERT_TRUE(h.redo(doc));
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.25);
  EXPECT_EQ(h.revision(), after);
}

TEST(History, RefusedEditIsNotRecordedAndLeavesNothingBehind) {
  Performance doc = make_test_performance();
  History h;
  EXPECT_FALSE(h.perform(doc, "half", track_part(TrackId::pelvis), [](Performance& d) {
    d.timeline.track(TrackId::pelvis).keys[0].time = 9.0;  // then refuses
    return false;
  }));
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.0);
  EXPECT_FALSE(h.can_undo());
}

TEST(History, OnlyDeclaredPartsAreRestored) {
  Performance doc = make_test_performance();
  History h;
  h.perform(doc, "g", kSettingsPart, [](Performance& d) { d.g = 1.62; return true; });
  h.perform(doc, "foot", track_part(TrackId::left_foot), [](Performance& d) { d.timeline.track(TrackId::left_foot).keys.pop_back(); return true; });
  h.undo(doc);
  EXPECT_EQ(doc.timeline.track(TrackId::left_foot).keys.size(), 5u);
  EXPECT_DOUBLE_EQ(doc.g, 1.62);
  h.undo(doc);
  EXPECT_DOUBLE_EQ(doc.g, 9.81);
}

TEST(History, NewEditCutsOffRedo) {
  Performance doc = make_test_performance();
  History h;
  h.perform(doc, "a", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.1); });
  h.perform(doc, "b", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.2); });
  h.undo(doc);
  h.perform(doc, "c", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.3); });
  EXPECT_FALSE(h.can_redo());
  EXPECT_EQ(h.size(), 2u);
  h.undo(doc);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.1);
}

TEST(History, MergedStepsAreOneEntryWithFreshRevisions) {
  Performance doc = make_test_performance();
  History h;
  uint64_t last = 0;
  for (int i = 1; i <= 5; ++i) {
    h.perform(doc, "drag", track_part(TrackId::pelvis), [i](Performance& d) { return set_first_pelvis_time(d, 0.01 * i); }, 7);
    EXPECT_NE(h.revision(), last);
    last = h.revision();
  }
  EXPECT_EQ(h.size(), 1u);
  h.undo(doc);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.0);
  h.redo(doc);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.05);
}

TEST(History, MergeCollectsPartsTouchedLater) {
  Performance doc = make_test_performance();
  History h;
  h.perform(doc, "drag", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.1); }, 3);
  h.perform(doc, "drag", track_part(TrackId::pelvis) | kSettingsPart, [](Performance& d) { d.g = 5.0; return set_first_pelvis_time(d, 0.2); }, 3);
  EXPECT_EQ(h.size(), 1u);
  h.undo(doc);
  EXPECT_DOUBLE_EQ(doc.g, 9.81);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.0);
  h.redo(doc);
  EXPECT_DOUBLE_EQ(doc.g, 5.0);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.2);
}

TEST(History, EndMergeAndUndoStartNewEntries) {
  Performance doc = make_test_performance();
  History h;
  h.perform(doc, "drag", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.1); }, 3);
  h.end_merge();
  h.perform(doc, "drag", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.2); }, 3);
  EXPECT_EQ(h.size(), 2u);
  h.undo(doc);
  h.perform(doc, "drag", track_part(TrackId::pelvis), [](Performance& d) { return set_first_pelvis_time(d, 0.3); }, 3);
  EXPECT_EQ(h.size(), 2u);
  h.undo(doc);
  EXPECT_DOUBLE_EQ(doc.timeline.track(TrackId::pelvis).keys[0].time, 0.1);
}

TEST(History, CaptureRestoreWholeDocument) {
  Performance doc = make_test_performance();
  const DocumentParts copy = capture(doc, kWholeDocument);
  Performance other;
  restore(other, copy);
  EXPECT_EQ(other.name, doc.name);
  EXPECT_EQ(other.poles.size(), 3u);
  EXPECT_EQ(other.routine.size(), 2u);
  EXPECT_EQ(other.timeline.jumps.size(), 1u);
  EXPECT_EQ(other.timeline.key_count(), doc.timeline.key_count());
  EXPECT_EQ(other.start_left_pole, 0);
}

}  // namespace
}  // namespace meihua::ui
