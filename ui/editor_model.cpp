#include "ui/editor_model.h"

#include "ui/model_caches.h"

#include "core/choreography/jump.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {

ModelCachesHolder::ModelCachesHolder() : caches_(std::make_unique<ModelCaches>()) {}
ModelCachesHolder::~ModelCachesHolder() = default;
ModelCachesHolder::ModelCachesHolder(const ModelCachesHolder&) : caches_(std::make_unique<ModelCaches>()) {}
ModelCachesHolder& ModelCachesHolder::operator=(const ModelCachesHolder&) {
  caches_ = std::make_unique<ModelCaches>();
  return *this;
}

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
  if (active) track = active->track;  // the curve editor and the highlighted row follow the box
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
  // Unique across models: caches keyed by (epoch, revision) never mistake one model's
  // document for another's that was made at the same address.
  static uint64_t epochs = 0;
  epoch = ++epochs;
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
  s.v0 = item->jump.v0;
  s.high_arc = item->jump.high_arc;
  // The centre of mass flies (jump.h): between the pelvis keys at takeoff and landing
  // when the timeline has them, else between the pole tops.
  glm::dvec3 a(from->top()), b(to->top());
  const auto& pelvis = doc.timeline.track(TrackId::pelvis).keys;
  const int ia = find_segment(pelvis, span.takeoff + 1e-6);
  const int ib = find_segment(pelvis, span.landing + 1e-6);
  if (ia >= 0 && ib > ia && std::abs(pelvis[static_cast<size_t>(ia)].time - span.takeoff) < 1e-6 &&
      std::abs(pelvis[static_cast<size_t>(ib)].time - span.landing) < 1e-6) {
    a = glm::dvec3(pelvis[static_cast<size_t>(ia)].position);
    b = glm::dvec3(pelvis[static_cast<size_t>(ib)].position);
  }
  s.distance = glm::length(glm::dvec2(b.x - a.x, b.z - a.z));
  s.rise = b.y - a.y;
  JumpSolution solution;
  const JumpJob job{s.distance, s.rise, s.v0, doc.g, &solution};
  if (!job.validate()) {
    s.problem = "jump: V0 and g must be numbers > 0";
    return s;
  }
  job.run();
  s.least_v0 = solution.least_v0;
  if (!solution.reachable) {
    s.problem = unreachable_jump_message(from->id, to->id, s.distance, s.rise, s.v0, doc.g);
    return s;
  }
  const JumpArc& arc = s.high_arc ? solution.high : solution.low;
  s.reachable = true;
  s.theta = arc.theta;
  s.apex = arc.apex;
  s.flight_time = arc.flight_time;
  return s;
}

std::vector<JumpStatus> compute_jump_status(const Performance& doc) {
  std::vector<JumpStatus> out;
  out.reserve(doc.timeline.jumps.size());
  for (const JumpSpan& span : doc.timeline.jumps) out.push_back(compute_jump_status(doc, span));
  return out;
}

}  // namespace meihua::ui
