// meihua editor: how the timeline is looked at (no ImGui): the visible time range, the
// playhead, playback and frame snapping. None of it is part of the document.
//
// Units: seconds and pixels; x is measured from the left edge of the key area.
#pragma once

#include <algorithm>

namespace meihua::ui {

struct TimelineView {
  static constexpr double kMinPixelsPerSecond = 0.25;  // a 75-minute routine fits 1150 px
  static constexpr double kMaxPixelsPerSecond = 4000.0;

  double fps = 30.0;                 // frames per second of the document, > 0
  double start = 0.0;                // time at x = 0, seconds (may be negative)
  double pixels_per_second = 120.0;  // zoom, in [kMin, kMax]
  double playhead = 0.0;             // seconds, in [0, duration]
  bool playing = false;
  bool loop = true;                  // playback wraps at the end instead of stopping
  // Preview range: playback runs (and loops) between the in and out points when set.
  double range_in = 0.0, range_out = -1.0;  // seconds; set when range_out > range_in
  double speed = 1.0;                       // playback speed, [kMinSpeed, kMaxSpeed]
  static constexpr double kMinSpeed = 0.25;
  static constexpr double kMaxSpeed = 2.0;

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
  // Playback: advances the playhead by dt seconds of wall time times `speed`; at the end
  // (of the preview range when set) it wraps to its start when looping, else stops there.
  void advance(double dt, double duration);

  bool has_range() const { return range_out > range_in; }
  // The in / out point at t (snapped, clamped to [0, duration]); an in point after the
  // out point (or an out point before the in point) moves the other end to the whole
  // range from / to it. clear_range() plays everything again.
  void set_in(double t, double duration);
  void set_out(double t, double duration);
  void clear_range() { range_in = 0.0, range_out = -1.0; }
  // Playback speed, clamped to [kMinSpeed, kMaxSpeed] (non-finite values are ignored).
  void set_speed(double s);
  // Where playback starts and ends: the preview range, else [0, duration].
  double play_start() const { return has_range() ? range_in : 0.0; }
  double play_end(double duration) const { return has_range() ? std::min(range_out, duration) : duration; }
};

}  // namespace meihua::ui
