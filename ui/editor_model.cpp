#include "ui/editor_model.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {

void Selection::click(const KeyRef& k, bool shift) {
  if (!shift) {
    keys.clear();
    keys.insert(k);
    active = k;
  } else if (keys.erase(k) == 0) {
    keys.insert(k);
    active = k;
  } else if (active && *active == k) {
    active = keys.empty() ? std::nullopt : std::optional<KeyRef>(*keys.rbegin());
  }
  track = k.track;
}

void Selection::box(const Performance& doc, double t0, double t1, TrackId first, TrackId last, bool additive) {
  if (t1 < t0) std::swap(t0, t1);
  if (last < first) std::swap(first, last);
  if (!additive) keys.clear();
  for (int ti = static_cast<int>(first); ti <= static_cast<int>(last) && ti < kTrackCount; ++ti) {
    const auto& ks = doc.timeline.tracks[static_cast<size_t>(ti)].keys;
    // Keys are sorted by time: only the ones inside [t0, t1] are visited.
    auto it = std::lower_bound(ks.begin(), ks.end(), t0, [](const Key& k, double t) { return k.time < t; });
    for (; it != ks.end() && it->time <= t1; ++it) {
      keys.insert({static_cast<TrackId>(ti), static_cast<int>(it - ks.begin())});
    }
  }
  active = keys.empty() ? std::nullopt : std::optional<KeyRef>(*keys.begin());
}

void Selection::select_all(const Performance& doc) {
  keys.clear();
  for (int ti = 0; ti < kTrackCount; ++ti) {
    const auto n = doc.timeline.tracks[static_cast<size_t>(ti)].keys.size();
    for (size_t i = 0; i < n; ++i) keys.insert({static_cast<TrackId>(ti), static_cast<int>(i)});
  }
  if (!active || !keys.count(*active)) active = keys.empty() ? std::nullopt : std::optional<KeyRef>(*keys.begin());
}

void Selection::clear() {
  keys.clear();
  active.reset();
}

namespace {
bool names_key(const Performance& doc, const KeyRef& k) {
  return k.index >= 0 && static_cast<size_t>(k.index) < doc.timeline.track(k.track).keys.size();
}
}  // namespace

void Selection::prune(const Performance& doc) {
  for (auto it = keys.begin(); it != keys.end();) {
    it = names_key(doc, *it) ? std::next(it) : keys.erase(it);
  }
  if (active && !names_key(doc, *active)) active = keys.empty() ? std::nullopt : std::optional<KeyRef>(*keys.rbegin());
  if (jump >= static_cast<int>(doc.timeline.jumps.size())) jump = doc.timeline.jumps.empty() ? -1 : static_cast<int>(doc.timeline.jumps.size()) - 1;
}

std::string EditorModel::autosave_path() const { return path.empty() ? std::string() : path + ".autosave"; }

void EditorModel::reset(Performance performance, std::string file_path) {
  doc = std::move(performance);
  path = std::move(file_path);
  history.clear();
  saved_revision = history.revision();
  autosaved_revision = saved_revision;
  selection = {};
  view.fps = doc.fps > 0.0 ? doc.fps : 30.0;
  view.playhead = 0.0;
  view.playing = false;
  status.clear();
  refresh();
}

void EditorModel::refresh() {
  view.fps = doc.fps > 0.0 ? doc.fps : 30.0;
  selection.prune(doc);
  jumps = compute_jump_status(doc);
  view.playhead = std::clamp(view.playhead, 0.0, std::max(duration(), 0.0));
}

JumpStatus compute_jump_status(const Performance& doc, const JumpSpan& span) {
  JumpStatus s;
  const Pole* from = doc.find_pole(span.from_pole);
  const Pole* to = doc.find_pole(span.to_pole);
  const RoutineItem* item = span.routine_index >= 0 && static_cast<size_t>(span.routine_index) < doc.routine.size()
                                ? &doc.routine[static_cast<size_t>(span.routine_index)]
                                : nullptr;
  if (!from || !to || !item) {
    s.problem = "jump has no routine item or pole (regenerate the keys from the routine)";
    return s;
  }
  const double g = doc.g;
  s.v0 = item->jump.v0;
  s.high_arc = item->jump.high_arc;
  s.distance = glm::length(glm::dvec2(to->ground - from->ground));
  s.rise = static_cast<double>(to->height) - static_cast<double>(from->height);
  const double R = s.distance, dh = s.rise, v = s.v0, v2 = v * v;
  // Least launch speed: V0² = g(Δh + √(R² + Δh²)) (SPEC §6).
  s.least_v0 = std::sqrt(std::max(0.0, g * (dh + std::sqrt(R * R + dh * dh))));
  char buf[200];
  if (!(v > 0.0) || !(g > 0.0)) {
    s.problem = "V0 and g must be > 0";
    return s;
  }
  if (R < 1e-6) {
    // Straight up: Δh = V0 T − g T²/2, landing on the way down.
    const double disc = v2 - 2.0 * g * dh;
    if (disc < 0.0) {
      std::snprintf(buf, sizeof buf, "pole %d is out of reach from pole %d: V0 %.2f m/s, least V0 %.2f m/s",
                    to->id, from->id, v, s.least_v0);
      s.problem = buf;
      return s;
    }
    s.theta = 0.5 * 3.14159265358979323846;
    s.flight_time = (v + std::sqrt(disc)) / g;
    s.apex = v2 / (2.0 * g);
    s.reachable = true;
    return s;
  }
  const double disc = v2 * v2 - g * (g * R * R + 2.0 * dh * v2);
  if (disc < 0.0) {
    std::snprintf(buf, sizeof buf, "pole %d is out of reach from pole %d (R %.2f m): V0 %.2f m/s, least V0 %.2f m/s",
                  to->id, from->id, R, v, s.least_v0);
    s.problem = buf;
    return s;
  }
  const double root = std::sqrt(disc);
  const double tan_theta = (v2 + (s.high_arc ? root : -root)) / (g * R);
  s.theta = std::atan(tan_theta);
  s.flight_time = R / (v * std::cos(s.theta));
  const double sin_theta = std::sin(s.theta);
  s.apex = v2 * sin_theta * sin_theta / (2.0 * g);
  s.reachable = std::isfinite(s.flight_time) && s.flight_time > 0.0;
  if (!s.reachable) s.problem = "no finite flight time";
  return s;
}

std::vector<JumpStatus> compute_jump_status(const Performance& doc) {
  std::vector<JumpStatus> out;
  out.reserve(doc.timeline.jumps.size());
  for (const JumpSpan& span : doc.timeline.jumps) out.push_back(compute_jump_status(doc, span));
  return out;
}

}  // namespace meihua::ui
