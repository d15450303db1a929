// ui/timeline_view.h: time <-> pixels, zoom, pan, snapping, scrubbing and playback.
#include "ui/timeline_view.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

TEST(TimelineView, TimeAndPixelsAreInverse) {
  TimelineView v;
  v.start = -0.5;
  v.pixels_per_second = 200.0;
  EXPECT_DOUBLE_EQ(v.x_of(0.0), 100.0);
  EXPECT_DOUBLE_EQ(v.time_at(v.x_of(1.234)), 1.234);
}

TEST(TimelineView, SnapsToFramesUnlessFree) {
  TimelineView v;
  v.fps = 30.0;
  EXPECT_DOUBLE_EQ(v.snap(0.51), 15.0 / 30.0);
  EXPECT_DOUBLE_EQ(v.snap(0.51, true), 0.51);
  v.fps = 24.0;
  EXPECT_DOUBLE_EQ(v.snap(1.0 / 24.0 * 7.4), 7.0 / 24.0);
}

TEST(TimelineView, ZoomKeepsTheTimeUnderTheMouse) {
  TimelineView v;
  const double x = 300.0;
  const double t = v.time_at(x);
  v.zoom_about(x, 2.5);
  EXPECT_NEAR(v.time_at(x), t, 1e-12);
  EXPECT_DOUBLE_EQ(v.pixels_per_second, 300.0);
  v.zoom_about(x, 1e9);
  EXPECT_DOUBLE_EQ(v.pixels_per_second, TimelineView::kMaxPixelsPerSecond);
  EXPECT_NEAR(v.time_at(x), t, 1e-12);
  v.zoom_about(x, 0.0);  // ignored
  EXPECT_DOUBLE_EQ(v.pixels_per_second, TimelineView::kMaxPixelsPerSecond);
  v.zoom_about(x, 1e-9);
  EXPECT_DOUBLE_EQ(v.pixels_per_second, TimelineView::kMinPixelsPerSecond);
}

TEST(TimelineView, PanMovesByPixels) {
  TimelineView v;
  v.pixels_per_second = 100.0;
  v.pan_pixels(50.0);
  EXPECT_DOUBLE_EQ(v.start, 0.5);
}

TEST(TimelineView, FrameRangeShowsItAll) {
  TimelineView v;
  v.frame_range(2.0, 12.0, 1000.0);
  EXPECT_LT(v.x_of(2.0), v.x_of(3.0));
  EXPECT_GT(v.x_of(2.0), 0.0);
  EXPECT_LT(v.x_of(12.0), 1000.0);
  EXPECT_GT(v.x_of(12.0), 900.0);
}

TEST(TimelineView, ScrubSnapsAndClamps) {
  TimelineView v;
  v.scrub_to(1.01, 5.0);
  EXPECT_DOUBLE_EQ(v.playhead, 1.0);
  EXPECT_EQ(v.frame(), 30);
  v.scrub_to(1.01, 5.0, true);
  EXPECT_DOUBLE_EQ(v.playhead, 1.01);
  v.scrub_to(-3.0, 5.0);
  EXPECT_DOUBLE_EQ(v.playhead, 0.0);
  v.scrub_to(9.0, 5.0);
  EXPECT_DOUBLE_EQ(v.playhead, 5.0);
}

TEST(TimelineView, StepFramesStopsPlaybackAndClamps) {
  TimelineView v;
  v.playing = true;
  v.playhead = 1.0;
  v.step_frames(1, 5.0);
  EXPECT_FALSE(v.playing);
  EXPECT_EQ(v.frame(), 31);
  v.step_frames(-2, 5.0);
  EXPECT_EQ(v.frame(), 29);
  v.step_frames(-1000, 5.0);
  EXPECT_DOUBLE_EQ(v.playhead, 0.0);
  v.step_frames(1000, 5.0);
  EXPECT_DOUBLE_EQ(v.playhead, 5.0);
}

TEST(TimelineView, PlaybackLoopsOrStops) {
  TimelineView v;
  v.toggle_play(2.0);
  EXPECT_TRUE(v.playing);
  v.advance(0.5, 2.0);
  EXPECT_DOUBLE_EQ(v.playhead, 0.5);
  v.advance(1.75, 2.0);
  EXPECT_NEAR(v.playhead, 0.25, 1e-12);
  EXPECT_TRUE(v.playing);
  v.loop = false;
  v.advance(5.0, 2.0);
  EXPECT_DOUBLE_EQ(v.playhead, 2.0);
  EXPECT_FALSE(v.playing);
  v.toggle_play(2.0);  // at the end: starts over
  EXPECT_DOUBLE_EQ(v.playhead, 0.0);
  EXPECT_TRUE(v.playing);
  v.toggle_play(2.0);
  v.advance(1.0, 2.0);  // paused: no motion
  EXPECT_DOUBLE_EQ(v.playhead, 0.0);
}

TEST(TimelineView, PlaybackOfAnEmptyTimelineStops) {
  TimelineView v;
  v.playing = true;
  v.advance(0.1, 0.0);
  EXPECT_FALSE(v.playing);
  EXPECT_DOUBLE_EQ(v.playhead, 0.0);
}

}  // namespace
}  // namespace meihua::ui
