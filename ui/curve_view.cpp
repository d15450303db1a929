#include "ui/curve_view.h"

#include "core/anim/transform.h"

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {
}

float channel_value(TrackId track, const glm::vec3& p, float yaw, int c) {
  if (is_swivel_track(track)) return p.x * kRadToDeg;
  return c < 3 ? p[c] : yaw * kRadToDeg;
}

int auto_channel(const std::vector<Key>& keys, TrackId track, size_t first, size_t last) {
  if (is_swivel_track(track) || keys.empty()) return is_swivel_track(track) ? 0 : 1;
  int best = 1;
  float best_range = -1.0f;
  last = std::min(last, keys.size() - 1);
  for (int c = 0; c < 3; ++c) {
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = first; i <= last; ++i) {
      lo = std::min(lo, keys[i].position[c]);
      hi = std::max(hi, keys[i].position[c]);
    }
    if (hi - lo > best_range + 1e-4f) {
      best_range = hi - lo;
      best = c;
    }
  }
  return best;
}

namespace {
std::optional<KeyRef> focus_on(const EditorModel& m, TrackId track) {
  const auto& keys = m.doc.timeline.track(track).keys;
  if (m.selection.active && m.selection.active->track == track && m.selection.active->index >= 0 &&
      static_cast<size_t>(m.selection.active->index) < keys.size()) {
    return m.selection.active;
  }
  return std::nullopt;
}
}  // namespace

void frame_curve_view(CurveView& view, const EditorModel& m, TrackId track, ChannelMask channels, bool whole_track) {
  const auto& keys = m.doc.timeline.track(track).keys;
  const std::optional<KeyRef> focus = focus_on(m, track);
  double t0 = 0.0, t1 = std::max(m.duration(), 1.0);
  if (!whole_track && focus) {
    // The active key with its neighbours: its two segments fill the view.
    const size_t i = static_cast<size_t>(focus->index);
    t0 = keys[i > 0 ? i - 1 : i].time;
    t1 = keys[std::min(i + 1, keys.size() - 1)].time;
    if (t1 - t0 < 0.2) t0 -= 0.1, t1 += 0.1;
  } else if (!keys.empty()) {
    t0 = keys.front().time;
    t1 = std::max(keys.back().time, t0 + 0.5);
  }
  const double pad = 0.04 * (t1 - t0);
  view.t0 = t0 - pad;
  view.t1 = t1 + pad;
  float lo = 1e30f, hi = -1e30f;
  // Sample the curves (flights and overshooting handles leave the key values' range).
  for (int i = 0; i <= 200; ++i) {
    const double t = view.t0 + (view.t1 - view.t0) * i / 200.0;
    const TrackValue v = evaluate_track(keys, t, m.doc.g);
    for (int c = 0; c < kChannelCount; ++c) {
      if (!(channels & channel_bit(c))) continue;
      const float y = channel_value(track, v.position, v.yaw, c);
      lo = std::min(lo, y);
      hi = std::max(hi, y);
    }
  }
  if (keys.empty() || lo > hi) lo = 0.0f, hi = 1.0f;
  if (hi - lo < 0.05f) {
    const float mid = 0.5f * (lo + hi);
    lo = mid - 0.05f;
    hi = mid + 0.05f;
  }
  const float vpad = 0.12f * (hi - lo);
  view.v0 = lo - vpad;
  view.v1 = hi + vpad;
  view.track = track;
  view.channels = channels;
  view.focus = focus;
}

bool follow_curve_subject(CurveView& view, const EditorModel& m, TrackId track, ChannelMask channels) {
  const std::optional<KeyRef> focus = focus_on(m, track);
  if (view.track == track && view.channels == channels && view.focus == focus) return false;
  frame_curve_view(view, m, track, channels, !focus);
  return true;
}

SegmentHandles segment_handles(const Key& a, const Key& b, TrackId track, int channel, float view_value_span) {
  const double va = channel_value(track, a.position, a.yaw, channel);
  const double vb = channel_value(track, b.position, b.yaw, channel);
  const double dt = b.time - a.time;
  const double dv = vb - va;
  SegmentHandles h;
  h.anchor1 = {a.time, va};
  h.anchor2 = {b.time, vb};
  // On the curve's own scale: the handles are the cubic's inner control points, so on a
  // flat segment (dv = 0) they lie on the flat line.
  h.handle1 = {a.time + a.ease.x1 * dt, va + a.ease.y1 * dv};
  h.handle2 = {a.time + a.ease.x2 * dt, va + a.ease.y2 * dv};
  const float span = std::isfinite(view_value_span) && view_value_span > 0.0f ? view_value_span : 1.0f;
  h.value_scale = std::abs(dv) < 1e-4 ? 0.25f * span : static_cast<float>(dv);
  return h;
}

std::optional<double> adjacent_key_time(const Performance& doc, double t, int dir) {
  std::optional<double> best;
  constexpr double eps = 1e-6;
  for (const Track& track : doc.timeline.tracks) {
    const auto& ks = track.keys;
    if (dir > 0) {
      auto it = std::upper_bound(ks.begin(), ks.end(), t + eps, [](double v, const Key& k) { return v < k.time; });
      if (it != ks.end() && (!best || it->time < *best)) best = it->time;
    } else {
      auto it = std::lower_bound(ks.begin(), ks.end(), t - eps, [](const Key& k, double v) { return k.time < v; });
      if (it != ks.begin() && (!best || std::prev(it)->time > *best)) best = std::prev(it)->time;
    }
  }
  return best;
}

}  // namespace meihua::ui
