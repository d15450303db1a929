#include "ui/timeline_view.h"

#include <algorithm>
#include <cmath>

namespace meihua::ui {

double TimelineView::snap(double t, bool free) const {
  if (free || !(fps > 0.0)) return t;
  return std::round(t * fps) / fps;
}

int TimelineView::frame() const { return static_cast<int>(std::floor(playhead * fps + 1e-6)); }

void TimelineView::zoom_about(double x, double factor) {
  if (!(factor > 0.0) || !std::isfinite(factor)) return;
  const double t = time_at(x);
  pixels_per_second = std::clamp(pixels_per_second * factor, kMinPixelsPerSecond, kMaxPixelsPerSecond);
  start = t - x / pixels_per_second;
}

void TimelineView::pan_pixels(double dx) {
  if (std::isfinite(dx)) start += dx / pixels_per_second;
}

void TimelineView::frame_range(double t0, double t1, double width) {
  if (!(width > 1.0)) return;
  if (t1 < t0) std::swap(t0, t1);
  const double span = std::max(t1 - t0, 2.0 * frame_duration());
  const double margin = 0.05 * span;
  pixels_per_second = std::clamp(width / (span + 2.0 * margin), kMinPixelsPerSecond, kMaxPixelsPerSecond);
  start = t0 - margin;
}

void TimelineView::scrub_to(double t, double duration, bool free) {
  if (!std::isfinite(t)) return;
  playhead = std::clamp(snap(t, free), 0.0, std::max(duration, 0.0));
}

void TimelineView::step_frames(int n, double duration) {
  playing = false;
  const double t = (frame() + n) / fps;
  playhead = std::clamp(t, 0.0, std::max(duration, 0.0));
}

void TimelineView::toggle_play(double duration) {
  const double lo = play_start(), hi = play_end(duration);
  // Play again from the start (of the preview range, also from outside it).
  if (!playing && (playhead >= hi - 1e-9 || (has_range() && playhead < lo))) playhead = lo;
  playing = !playing;
}

void TimelineView::advance(double dt, double duration) {
  if (!playing || !(dt > 0.0)) return;
  if (!(duration > 0.0)) {
    playhead = 0.0;
    playing = false;
    return;
  }
  const double lo = play_start(), hi = play_end(duration);
  if (!(hi > lo)) {
    playhead = lo;
    playing = false;
    return;
  }
  if (playhead < lo || playhead > hi) playhead = lo;
  playhead += dt * speed;
  if (playhead >= hi) {
    if (loop) {
      playhead = lo + std::fmod(playhead - lo, hi - lo);
    } else {
      playhead = hi;
      playing = false;
    }
  }
}

void TimelineView::set_in(double t, double duration) {
  if (!std::isfinite(t)) return;
  range_in = std::clamp(snap(t), 0.0, std::max(duration, 0.0));
  if (!(range_out > range_in)) range_out = std::max(duration, range_in);
}

void TimelineView::set_out(double t, double duration) {
  if (!std::isfinite(t)) return;
  const double out = std::clamp(snap(t), 0.0, std::max(duration, 0.0));
  if (!(out > range_in)) range_in = 0.0;
  range_out = out;
}

void TimelineView::set_speed(double s) {
  if (std::isfinite(s)) speed = std::clamp(s, kMinSpeed, kMaxSpeed);
}

}  // namespace meihua::ui
