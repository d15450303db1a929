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
  if (!playing && playhead >= duration) playhead = 0.0;  // play again from the start
  playing = !playing;
}

void TimelineView::advance(double dt, double duration) {
  if (!playing || !(dt > 0.0)) return;
  if (!(duration > 0.0)) {
    playhead = 0.0;
    playing = false;
    return;
  }
  playhead += dt;
  if (playhead >= duration) {
    if (loop) {
      playhead = std::fmod(playhead, duration);
    } else {
      playhead = duration;
      playing = false;
    }
  }
}

}  // namespace meihua::ui
