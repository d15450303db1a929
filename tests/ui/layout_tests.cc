// ui/editor_ui.h: the fixed tiling of the window and frame statistics.
#include "ui/editor_app.h"
#include "ui/editor_ui.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

TEST(Layout, TilesTheWindowWithoutGapsOrOverlaps) {
  for (auto [w, h] : {std::pair{1280.0f, 720.0f}, {1920.0f, 1080.0f}, {800.0f, 600.0f}}) {
    const Layout l = compute_layout(w, h);
    EXPECT_FLOAT_EQ(l.viewport.x + l.viewport.w, l.curves.x);
    if (h >= 720.0f) {  // the jump panel under the curves
      EXPECT_FLOAT_EQ(l.curves.y + l.curves.h, l.jump.y);
      EXPECT_FLOAT_EQ(l.jump.y + l.jump.h, l.timeline.y);
      EXPECT_FLOAT_EQ(l.viewport.y + l.viewport.h, l.timeline.y);
    } else {  // a short window: under the viewport, the curves get the whole column
      EXPECT_FLOAT_EQ(l.viewport.y + l.viewport.h, l.jump.y);
      EXPECT_FLOAT_EQ(l.jump.y + l.jump.h, l.timeline.y);
      EXPECT_FLOAT_EQ(l.curves.y + l.curves.h, l.timeline.y);
    }
    EXPECT_FLOAT_EQ(l.timeline.y + l.timeline.h, l.status.y);
    EXPECT_FLOAT_EQ(l.status.y + l.status.h, h);
    EXPECT_FLOAT_EQ(l.curves.x + l.curves.w, w);
    EXPECT_GT(l.viewport.w, 100.0f);
    EXPECT_GT(l.timeline.h, 139.0f);
  }
}

TEST(Layout, SameSizeSameLayout) {
  const Layout a = compute_layout(1280, 720), b = compute_layout(1280, 720);
  EXPECT_EQ(a.timeline.y, b.timeline.y);
  EXPECT_EQ(a.viewport.w, b.viewport.w);
}

TEST(FrameStats, MedianAndP95) {
  EXPECT_EQ(frame_stats({}).median, 0.0);
  std::vector<double> ms;
  for (int i = 1; i <= 100; ++i) ms.push_back(i);
  const FrameStats s = frame_stats(ms);
  EXPECT_NEAR(s.median, 50.5, 0.51);
  EXPECT_NEAR(s.p95, 95.0, 1.01);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
}

}  // namespace
}  // namespace meihua::ui
