// ui/commands.h regenerate: keys rebuilt from the routine, undoable; a broken routine is
// refused and leaves the keys alone.
#include "ui/commands.h"

#include "core/choreography/demo_performance.h"
#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

TEST(Regenerate, RebuildsTheDemoKeysAndUndoes) {
  EditorModel m;
  m.reset(make_demo_performance(), "");
  const size_t generated = m.doc.timeline.key_count();
  ASSERT_GT(generated, 100u);
  const double t1 = m.doc.timeline.track(TrackId::pelvis).keys[1].time;
  ASSERT_TRUE(set_key_time(m, {TrackId::pelvis, 1}, t1 + 2.0 / 30.0, false));
  m.selection.click({TrackId::pelvis, 2}, false);
  ASSERT_TRUE(delete_selected(m));
  ASSERT_TRUE(regenerate(m)) << m.status;
  EXPECT_EQ(m.doc.timeline.key_count(), generated);
  EXPECT_DOUBLE_EQ(m.doc.timeline.track(TrackId::pelvis).keys[1].time, t1);
  EXPECT_EQ(m.jumps.size(), m.doc.timeline.jumps.size());
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.timeline.key_count(), generated - 1);
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(m.doc.timeline.key_count(), generated);
}

TEST(Regenerate, ABrokenRoutineIsRefused) {
  EditorModel m = test::make_test_model();
  m.doc.start_left_pole = 99;  // no such pole: the choreography cannot place the feet
  const size_t keys = m.doc.timeline.key_count();
  EXPECT_FALSE(regenerate(m));
  EXPECT_FALSE(m.status.empty());
  EXPECT_EQ(m.doc.timeline.key_count(), keys);
  EXPECT_FALSE(m.history.can_undo());
}

}  // namespace
}  // namespace meihua::ui
