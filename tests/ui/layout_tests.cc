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

// Every panel keeps a usable size from the smallest window up, and growing the window
// only ever grows the viewport and the timeline (the panels beside them keep their size
// or grow too): nothing jumps or collapses as the window is resized.
TEST(Layout, PanelsGrowWithTheWindowAndNeverCollapse) {
  const Layout* previous = nullptr;
  Layout last{};
  for (float w = 640.0f; w <= 2560.0f; w += 160.0f) {
    const float h = w * 9.0f / 16.0f;
    const Layout l = compute_layout(w, h);
    for (const auto* r : {&l.viewport, &l.curves, &l.jump, &l.timeline, &l.status}) {
      EXPECT_GT(r->w, 0.0f) << w;
      EXPECT_GT(r->h, 0.0f) << w;
      EXPECT_GE(r->x, 0.0f) << w;
      EXPECT_GE(r->y, 0.0f) << w;
      EXPECT_LE(r->x + r->w, w + 1e-3f) << w;
      EXPECT_LE(r->y + r->h, h + 1e-3f) << w;
    }
    if (previous) {
      EXPECT_GE(l.viewport.w, previous->viewport.w) << w;
      EXPECT_GE(l.viewport.h, previous->viewport.h) << w;
      EXPECT_GE(l.timeline.w, previous->timeline.w) << w;
      EXPECT_GE(l.curves.w, previous->curves.w) << w;
      // (The jump panel moves from the side column to under the viewport on short windows,
      // so the side panels need not grow with the window; each still fits, as checked above.)
    }
    last = l;
    previous = &last;
  }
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
