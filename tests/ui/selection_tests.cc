// ui/editor_model.h Selection: click, shift-click, box select, prune.
#include "ui/editor_model.h"

#include "ui_fixture.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

using test::make_test_performance;

TEST(Selection, ClickReplacesShiftClickToggles) {
  Selection s;
  s.click({TrackId::pelvis, 1}, false);
  s.click({TrackId::pelvis, 2}, false);
  EXPECT_EQ(s.keys.size(), 1u);
  EXPECT_TRUE(s.contains({TrackId::pelvis, 2}));
  s.click({TrackId::left_foot, 0}, true);
  EXPECT_EQ(s.keys.size(), 2u);
  EXPECT_EQ(s.active, (KeyRef{TrackId::left_foot, 0}));
  EXPECT_EQ(s.track, TrackId::left_foot);
  s.click({TrackId::left_foot, 0}, true);
  EXPECT_EQ(s.keys.size(), 1u);
  EXPECT_EQ(s.active, (KeyRef{TrackId::pelvis, 2}));
}

TEST(Selection, BoxSelectsKeysInsideTimeAndTracks) {
  const Performance doc = make_test_performance();
  Selection s;
  s.box(doc, 0.9, 1.6, TrackId::pelvis, TrackId::left_foot, false);
  // pelvis 1.0, 1.5 and left_foot 1.0, 1.5
  EXPECT_EQ(s.keys.size(), 4u);
  EXPECT_TRUE(s.contains({TrackId::pelvis, 2}));
  EXPECT_TRUE(s.contains({TrackId::pelvis, 3}));
  EXPECT_TRUE(s.contains({TrackId::left_foot, 1}));
  EXPECT_TRUE(s.contains({TrackId::left_foot, 2}));
  // Reversed arguments mean the same box; additive keeps what was there.
  s.box(doc, 0.6, 0.4, TrackId::pelvis, TrackId::pelvis, true);
  EXPECT_EQ(s.keys.size(), 5u);
  s.box(doc, 0.4, 0.6, TrackId::pelvis, TrackId::pelvis, false);
  EXPECT_EQ(s.keys.size(), 1u);
  s.box(doc, 10.0, 11.0, TrackId::pelvis, TrackId::right_leg_swivel, false);
  EXPECT_TRUE(s.keys.empty());
  EXPECT_FALSE(s.active.has_value());
}

TEST(Selection, SelectAllAndClear) {
  const Performance doc = make_test_performance();
  Selection s;
  s.select_all(doc);
  EXPECT_EQ(s.keys.size(), doc.timeline.key_count());
  s.clear();
  EXPECT_TRUE(s.keys.empty());
  EXPECT_FALSE(s.active);
}

TEST(Selection, PruneDropsKeysThatAreGone) {
  Performance doc = make_test_performance();
  Selection s;
  s.click({TrackId::pelvis, 5}, false);
  s.click({TrackId::pelvis, 0}, true);
  s.jump = 3;
  doc.timeline.track(TrackId::pelvis).keys.resize(3);
  s.prune(doc);
  EXPECT_EQ(s.keys.size(), 1u);
  EXPECT_EQ(s.active, (KeyRef{TrackId::pelvis, 0}));
  EXPECT_EQ(s.jump, 0);
}

}  // namespace
}  // namespace meihua::ui
