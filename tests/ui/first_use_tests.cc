// What an animator's first real use of the editor found (each test failed before its fix):
// the autosave left behind by "close without saving", float noise and stale data in the
// saved file, undo entries for no change, a curve view that kept a stale range, handles
// off a flat curve, a camera under the floor, a key marker with nothing to tie it to the
// body, pole labels over the legs; and the basics: preview range and speed, previous /
// next key, key taps counted from the window's callback, a layout that never overlaps.
#include "ui/curve_view.h"
#include "ui/editor_ui.h"
#include "ui/key_taps.h"
#include "ui/scene_frame.h"

#include "core/io/performance_io.h"
#include "ui_fixture.h"

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

namespace meihua::ui {
namespace {

namespace fs = std::filesystem;
using test::make_test_model;
using test::scratch_dir;
using test::times;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string saved_fixture(const std::string& dir) {
  const std::string path = dir + "/perf.json";
  EXPECT_FALSE(save_performance(test::make_test_performance(), path).has_value());
  return path;
}

// ---- closing without saving ------------------------------------------------------------

TEST(FirstUse, CloseWithoutSavingRemovesTheAutosave) {
  const std::string path = saved_fixture(scratch_dir("close_discard"));
  EditorModel m;
  ASSERT_TRUE(open_file(m, path));
  m.autosave_interval = 1.0;
  ASSERT_TRUE(set_key_time(m, {TrackId::pelvis, 1}, 0.6, false));
  autosave_tick(m, 10.0);
  ASSERT_TRUE(autosave_tick(m, 12.0));
  ASSERT_TRUE(fs::exists(m.autosave_path()));
  close_without_saving(m);
  EXPECT_FALSE(fs::exists(path + ".autosave"));
  EXPECT_FALSE(autosave_tick(m, 100.0));  // and nothing is written after it
  EditorModel next;
  ASSERT_TRUE(open_file(next, path));
  EXPECT_EQ(pending_autosave(next), "");  // the next launch offers nothing
}

// ---- what the file keeps ---------------------------------------------------------------

// Every number in the saved "ease" arrays has at most 4 decimals (no float noise).
void expect_tidy_ease(const std::string& text) {
  const std::regex ease(R"re("ease"\s*:\s*\[([^\]]*)\])re");
  int arrays = 0;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), ease); it != std::sregex_iterator(); ++it) {
    ++arrays;
    std::stringstream list((*it)[1].str());
    std::string number;
    while (std::getline(list, number, ',')) {
      const auto dot = number.find('.');
      const std::string trimmed = number.substr(0, number.find_last_not_of(" \n") + 1);
      if (dot != std::string::npos) {
        EXPECT_LE(trimmed.size() - dot - 1, 4u) << "ease number " << trimmed;
      }
    }
  }
  EXPECT_GT(arrays, 0);
}

TEST(FirstUse, PresetsAndHandleDragsSaveShortNumbers) {
  const std::string dir = scratch_dir("tidy_ease");
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 0}, false);
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_out));
  EXPECT_EQ(m.doc.timeline.track(TrackId::pelvis).keys[0].ease.x2, 0.58f);
  m.selection.click({TrackId::pelvis, 1}, false);
  HandleDrag drag;
  ASSERT_TRUE(begin_handle_drag(m, drag, {TrackId::pelvis, 1}, 1));
  ASSERT_TRUE(drag_handle(m, drag, {0.0123456f, 0.1f / 3.0f}, false));
  end_drag(m);
  ASSERT_TRUE(save(m, dir + "/out.json"));
  const std::string text = read_text(dir + "/out.json");
  EXPECT_EQ(text.find("0.58000004"), std::string::npos);
  expect_tidy_ease(text);
}

TEST(FirstUse, HoldDropsTheOldEaseFromTheFile) {
  const std::string dir = scratch_dir("hold_ease");
  EditorModel m = make_test_model();  // every key has the default ease: no "ease" in the file
  m.selection.click({TrackId::left_foot, 0}, false);
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_out));
  ASSERT_TRUE(save(m, dir + "/eased.json"));
  EXPECT_NE(read_text(dir + "/eased.json").find("\"ease\""), std::string::npos);
  ASSERT_TRUE(apply_preset(m, EasePreset::hold));
  ASSERT_TRUE(save(m, dir + "/out.json"));
  PerformanceLoadResult back = load_performance(dir + "/out.json");
  ASSERT_TRUE(back.ok());
  const Key& k = back.performance->timeline.track(TrackId::left_foot).keys[0];
  EXPECT_EQ(k.interp, Interp::hold);
  const Ease none = Key{}.ease;
  EXPECT_TRUE(k.ease.x1 == none.x1 && k.ease.y1 == none.y1 && k.ease.x2 == none.x2 && k.ease.y2 == none.y2)
      << "a held key kept its old ease " << k.ease.x1 << " " << k.ease.y1 << " " << k.ease.x2 << " " << k.ease.y2;
  EXPECT_EQ(read_text(dir + "/out.json").find("\"ease\""), std::string::npos);  // no stale ease array
}

TEST(FirstUse, InOutPresetKeepsTheDefaultOutOfTheFile) {
  const std::string dir = scratch_dir("in_out_ease");
  EditorModel m = make_test_model();
  m.selection.click({TrackId::left_foot, 0}, false);
  ASSERT_TRUE(apply_preset(m, EasePreset::linear));
  ASSERT_TRUE(apply_preset(m, EasePreset::ease_in_out));
  ASSERT_TRUE(save(m, dir + "/out.json"));
  EXPECT_EQ(read_text(dir + "/out.json").find("\"ease\""), std::string::npos);
}

TEST(FirstUse, PastingOntoAnIdenticalKeyIsNoEdit) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 2}, false);  // 1.0
  ASSERT_TRUE(copy_selected(m));
  paste(m, 1.0);
  EXPECT_FALSE(m.history.can_undo()) << "undo entry " << m.history.undo_label();
  EXPECT_FALSE(m.dirty());
  EXPECT_EQ(times(m, TrackId::pelvis).size(), 6u);
  ASSERT_TRUE(paste(m, 0.2));  // a real paste
  EXPECT_EQ(m.history.undo_label(), "paste 1 key");
  m.selection.click({TrackId::pelvis, 0}, false);
  m.selection.click({TrackId::pelvis, 1}, true);
  ASSERT_TRUE(copy_selected(m));
  ASSERT_TRUE(paste(m, 2.8));
  EXPECT_EQ(m.history.undo_label(), "paste 2 keys");
}

// ---- the curve editor follows what is being edited -------------------------------------

TEST(FirstUse, BoxSelectAndPasteMoveTheCurveEditorToTheirTrack) {
  EditorModel m = make_test_model();
  m.selection.click({TrackId::pelvis, 1}, false);
  m.selection.box(m.doc, 0.9, 2.1, TrackId::left_foot, TrackId::left_foot, false);
  ASSERT_TRUE(m.selection.active);
  EXPECT_EQ(m.selection.active->track, TrackId::left_foot);
  EXPECT_EQ(m.selection.track, TrackId::left_foot);
  // Copy a left-foot key, show the pelvis, paste: the curve editor shows the pasted key.
  m.selection.click({TrackId::left_foot, 1}, false);
  ASSERT_TRUE(copy_selected(m));
  m.selection.click({TrackId::pelvis, 1}, false);
  ASSERT_TRUE(paste(m, 0.4));
  EXPECT_EQ(m.selection.track, TrackId::left_foot);
}

TEST(FirstUse, CurveViewFramesAnInsertedOrPastedKey) {
  EditorModel m = make_test_model();
  CurveView view;
  m.selection.click({TrackId::pelvis, 1}, false);  // 0.5: framed around 0.0 .. 1.0
  follow_curve_subject(view, m, TrackId::pelvis, channel_bit(kChannelY));
  EXPECT_LT(view.t1, 1.2);
  m.view.playhead = 2.2;
  ASSERT_TRUE(insert_key(m, TrackId::pelvis, 2.2));  // I at the playhead, far right of the view
  follow_curve_subject(view, m, TrackId::pelvis, channel_bit(kChannelY));
  EXPECT_LE(view.t0, 2.2);
  EXPECT_GE(view.t1, 2.2);
  // ctrl+V of that key at 0.2: the view goes back there.
  ASSERT_TRUE(copy_selected(m));
  ASSERT_TRUE(paste(m, 0.2));
  follow_curve_subject(view, m, TrackId::pelvis, channel_bit(kChannelY));
  EXPECT_LE(view.t0, 0.2);
  EXPECT_GE(view.t1, 0.2);
  // The value range holds the curve there.
  const float v = evaluate_track(m.doc.timeline.track(TrackId::pelvis).keys, 0.2, m.doc.g).position.y;
  EXPECT_GE(v, view.v0);
  EXPECT_LE(v, view.v1);
  // Dragging the key (same active key) keeps the view where it is.
  const CurveView before = view;
  EXPECT_FALSE(follow_curve_subject(view, m, TrackId::pelvis, channel_bit(kChannelY)));
  EXPECT_EQ(view.t0, before.t0);
}

TEST(FirstUse, FlatSegmentHandlesLieOnTheCurve) {
  Key a = test::make_key(0.0, {0.0f, 0.19f, 0.0f});
  Key b = test::make_key(1.0, {0.5f, 0.19f, 0.0f});
  a.ease = {0.3f, 0.4f, 0.7f, 0.6f};
  const SegmentHandles h = segment_handles(a, b, TrackId::pelvis, kChannelY, 0.3f);
  EXPECT_NEAR(h.handle1.y, 0.19, 1e-6);
  EXPECT_NEAR(h.handle2.y, 0.19, 1e-6);
  EXPECT_NEAR(h.handle1.x, 0.3, 1e-6);
  EXPECT_NEAR(h.handle2.x, 0.7, 1e-6);
  EXPECT_GT(h.value_scale, 0.0f);  // a vertical drag still moves them
  // A sloped segment: the cubic's control points.
  const SegmentHandles s = segment_handles(a, b, TrackId::pelvis, kChannelX, 0.3f);
  EXPECT_NEAR(s.handle1.y, 0.4 * 0.5, 1e-6);
  EXPECT_NEAR(s.handle2.y, 0.6 * 0.5, 1e-6);
}

TEST(FirstUse, SeveralChannelsFrameTogether) {
  EditorModel m = make_test_model();
  CurveView view;
  frame_curve_view(view, m, TrackId::pelvis, kChannelsXyz, true);
  EXPECT_LE(view.v0, 0.0f);   // x starts at 0
  EXPECT_GE(view.v1, 2.7f);   // y reaches 2.7
}

TEST(FirstUse, UpDownFindThePreviousAndNextKey) {
  EditorModel m = make_test_model();
  EXPECT_EQ(adjacent_key_time(m.doc, 0.7, +1), 1.0);
  EXPECT_EQ(adjacent_key_time(m.doc, 0.7, -1), 0.5);
  EXPECT_EQ(adjacent_key_time(m.doc, 1.0, +1), 1.5);  // strictly after
  EXPECT_EQ(adjacent_key_time(m.doc, 0.0, -1), std::nullopt);
  EXPECT_EQ(adjacent_key_time(m.doc, 2.5, +1), std::nullopt);
}

// ---- the viewport ----------------------------------------------------------------------

TEST(FirstUse, OrbitingNeverTakesTheCameraUnderTheFloor) {
  EditorModel m = make_test_model();
  std::vector<render::ScenePole> poles;
  for (const Pole& p : m.doc.poles) poles.push_back({p.id, p.ground.x, p.ground.y, p.height, p.radius});
  render::OrbitCamera cam = render::frame_stage(poles, 16.0f / 9.0f);
  // Dragging up 300 px in the viewport (0.008 rad a pixel), in steps as the frames come.
  for (int i = 0; i < 30; ++i) cam.orbit(0.0f, -10 * 0.008f);
  EXPECT_GE(cam.position().y, render::kCameraFloorClearance - 1e-4f);
  for (int i = 0; i < 30; ++i) cam.pan(0.0f, -0.2f);  // panning down
  EXPECT_GE(cam.position().y, render::kCameraFloorClearance - 1e-4f);
  for (int i = 0; i < 10; ++i) cam.zoom(1.5f);
  EXPECT_GE(cam.position().y, render::kCameraFloorClearance - 1e-4f);
}

TEST(FirstUse, KeyMarkerAwayFromThePlayheadSaysWhereTheBodyIs) {
  EditorModel m = make_test_model();
  m.view.playhead = 0.5;
  auto at_key = effector_marker(m, {TrackId::pelvis, 1}, nullptr);
  ASSERT_TRUE(at_key);
  EXPECT_FALSE(at_key->now);  // the playhead is at the key: one place
  m.view.playhead = 2.0;
  auto away = effector_marker(m, {TrackId::pelvis, 1}, nullptr);
  ASSERT_TRUE(away && away->now);
  EXPECT_NEAR(away->now->x, 2.4f, 1e-4f);  // the pelvis at 2.0 s
  EXPECT_NEAR(away->at_key.x, 0.6f, 1e-4f);
}

TEST(FirstUse, PoleLabelsStayOffThePerformersLegs) {
  EditorModel m = make_test_model();
  for (const Pole& p : m.doc.poles) {
    const glm::vec3 a = pole_label_anchor(p);
    EXPECT_LT(a.y, 0.5f * p.height);  // well below the top, where the feet stand
    EXPECT_FLOAT_EQ(a.x, p.ground.x);
  }
}

// ---- playback ----------------------------------------------------------------------------

TEST(FirstUse, PreviewRangeLoopsBetweenInAndOut) {
  TimelineView v;
  v.fps = 30.0;
  v.set_in(1.0, 3.0);
  v.set_out(2.0, 3.0);
  ASSERT_TRUE(v.has_range());
  v.playhead = 0.2;
  v.toggle_play(3.0);
  EXPECT_DOUBLE_EQ(v.playhead, 1.0);  // starts at the in point
  v.advance(0.5, 3.0);
  EXPECT_NEAR(v.playhead, 1.5, 1e-9);
  v.advance(0.75, 3.0);
  EXPECT_NEAR(v.playhead, 1.25, 1e-9);  // wrapped inside [1, 2]
  v.loop = false;
  v.advance(2.0, 3.0);
  EXPECT_DOUBLE_EQ(v.playhead, 2.0);
  EXPECT_FALSE(v.playing);
  v.clear_range();
  EXPECT_FALSE(v.has_range());
}

TEST(FirstUse, PlaybackSpeed) {
  TimelineView v;
  v.set_speed(0.5);
  v.playing = true;
  v.advance(1.0, 10.0);
  EXPECT_NEAR(v.playhead, 0.5, 1e-9);
  v.set_speed(9.0);
  EXPECT_DOUBLE_EQ(v.speed, TimelineView::kMaxSpeed);
  v.set_speed(0.0);
  EXPECT_DOUBLE_EQ(v.speed, TimelineView::kMinSpeed);
}

TEST(FirstUse, EveryKeyTapIsKept) {
  KeyTaps taps;
  for (int i = 0; i < 10; ++i) {
    taps.push(262, 1, 0);  // press
    taps.push(262, 0, 0);  // release, within the same frame
  }
  taps.push(263, 2, 0);  // a repeat
  const auto got = taps.take();
  ASSERT_EQ(got.size(), 11u);
  EXPECT_TRUE(got.back().repeat);
  EXPECT_EQ(taps.pending(), 0u);
}

// ---- layout ------------------------------------------------------------------------------

bool overlap(const Rect& a, const Rect& b) {
  return a.x < b.x + b.w - 0.01f && b.x < a.x + a.w - 0.01f && a.y < b.y + b.h - 0.01f && b.y < a.y + a.h - 0.01f;
}

TEST(FirstUse, PanelsNeverOverlapOrLeaveTheWindow) {
  for (float w : {200.0f, 640.0f, kMinWindowWidth, 1024.0f, 1280.0f, 1920.0f}) {
    for (float h : {150.0f, 400.0f, kMinWindowHeight, 720.0f, 1080.0f}) {
      const Layout l = compute_layout(w, h);
      const Rect all[] = {l.menu, l.viewport, l.curves, l.jump, l.timeline, l.status};
      for (size_t i = 0; i < 6; ++i) {
        EXPECT_GE(all[i].x, 0.0f);
        EXPECT_GE(all[i].y, 0.0f);
        EXPECT_GE(all[i].w, 0.0f);
        EXPECT_GE(all[i].h, 0.0f);
        EXPECT_LE(all[i].x + all[i].w, w + 0.01f) << w << "x" << h << " panel " << i;
        EXPECT_LE(all[i].y + all[i].h, h + 0.01f) << w << "x" << h << " panel " << i;
        for (size_t j = i + 1; j < 6; ++j) EXPECT_FALSE(overlap(all[i], all[j])) << w << "x" << h << " panels " << i << " " << j;
      }
    }
  }
}

TEST(FirstUse, AtTheSmallestWindowEveryPanelHasRoom) {
  const Layout l = compute_layout(kMinWindowWidth, kMinWindowHeight);
  EXPECT_GE(l.curves.h, 230.0f);   // toolbar, key fields and a plot of ~120 px
  EXPECT_GE(l.jump.h, 118.0f);     // five lines
  EXPECT_GE(l.viewport.h, 100.0f);
  EXPECT_GE(l.timeline.h, 150.0f);
}

}  // namespace
}  // namespace meihua::ui

namespace meihua::ui {
namespace {

// The performer framed (shift+F, the follow camera, render --camera follow) fills a
// sensible part of the view: between a third and nine tenths of its height, centred.
TEST(FirstUse, FramingThePerformerFillsTheView) {
  std::vector<glm::mat4> joints;
  for (int i = 0; i <= 10; ++i) joints.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(3.0f, 1.8f + 0.2f * i, -2.0f)));
  const glm::mat4 head = glm::translate(glm::mat4(1.0f), glm::vec3(3.3f, 3.6f, -2.0f));
  render::OrbitCamera from;
  const render::OrbitCamera cam = render::frame_performer(joints, head, from, 16.0f / 9.0f);
  EXPECT_EQ(cam.yaw, from.yaw);
  EXPECT_EQ(cam.pitch, from.pitch);
  const glm::mat4 vp = cam.projection(16.0f / 9.0f) * cam.view();
  float lo = 1e9f, hi = -1e9f;
  for (const glm::mat4& j : joints) {
    const glm::vec4 c = vp * j[3];
    lo = std::min(lo, c.y / c.w);
    hi = std::max(hi, c.y / c.w);
  }
  const float fraction = 0.5f * (hi - lo);  // NDC spans 2
  EXPECT_GT(fraction, 0.33f);
  EXPECT_LT(fraction, 0.9f);
  EXPECT_LT(std::abs(0.5f * (hi + lo)), 0.25f);  // about the middle
}

TEST(FirstUse, CameraFollowEasesTowardThePerformer) {
  render::OrbitCamera cam, framed;
  framed.target = {4.0f, 2.0f, 0.0f};
  render::CameraFollow follow;
  follow.step(cam, framed, 1.0f / 30.0f, false);
  EXPECT_EQ(cam.target, framed.target);  // the first step jumps there
  framed.target = {5.0f, 2.0f, 0.0f};
  follow.step(cam, framed, 1.0f / 30.0f, false);
  EXPECT_GT(cam.target.x, 4.0f);
  EXPECT_LT(cam.target.x, 4.5f);  // smoothed, not a jump
  for (int i = 0; i < 90; ++i) follow.step(cam, framed, 1.0f / 30.0f, false);
  EXPECT_NEAR(cam.target.x, 5.0f, 1e-3f);
}

}  // namespace
}  // namespace meihua::ui

namespace meihua::ui {
namespace {

// Frame all (Home) shows the whole of a long routine: the 10 000-key demo lasts 1332 s.
TEST(FirstUse, FrameAllShowsALongRoutine) {
  TimelineView v;
  v.frame_range(0.0, 1332.4, 1148.0);
  EXPECT_GE(v.x_of(0.0), 0.0);
  EXPECT_LE(v.x_of(1332.4), 1148.0);
}

}  // namespace
}  // namespace meihua::ui
