// meihua editor: how the timeline is looked at (no ImGui): the visible time range, the
// playhead, playback and frame snapping. None of it is part of the document.
//
// Units: seconds and pixels; x is measured from the left edge of the key area.
#pragma once

namespace meihua::ui {

struct TimelineView {
  static constexpr double kMinPixelsPerSecond = 4.0;
  static constexpr double kMaxPixelsPerSecond = 4000.0;

  double fps = 30.0;                 // frames per second of the document, > 0
  double start = 0.0;                // time at x = 0, seconds (may be negative)
  double pixels_per_second = 120.0;  // zoom, in [kMin, kMax]
  double playhead = 0.0;             // seconds, in [0, duration]
  bool playing = false;
  bool loop = true;                  // playback wraps at the end instead of stopping

  double x_of(double t) const { return (t - start) * pixels_per_second; }
  double time_at(double x) const { return start + x / pixels_per_second; }
  double frame_duration() const { return 1.0 / fps; }
  // Nearest whole frame of t, or t itself when `free` (the snapping modifier is held).
  double snap(double t, bool free = false) const;
  // The frame the playhead is in (floor), counting from 0.
  int frame() const;

  // Zooms by `factor` (> 1 zooms in) keeping the time under x where it is.
  void zoom_about(double x, double factor);
  // Scrolls by dx pixels (positive moves the view to later times).
  void pan_pixels(double dx);
  // Shows [t0, t1] across `width` pixels with a small margin either side.
  void frame_range(double t0, double t1, double width);

  // Moves the playhead to t (snapped unless free), clamped to [0, duration].
  void scrub_to(double t, double duration, bool free = false);
  // Steps n whole frames from the playhead's frame, clamped to [0, duration].
  void step_frames(int n, double duration);
  void toggle_play(double duration);
  // Playback: advances the playhead by dt seconds of wall time; at the end it wraps to
  // 0 when looping, else stops there.
  void advance(double dt, double duration);
};

}  // namespace meihua::ui
