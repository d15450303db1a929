#include "ui/commands.h"

#include "core/io/file_io.h"
#include "core/choreography/jump_retime.h"
#include "core/io/performance_io.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "core/choreography/choreography.h"

namespace meihua::ui {

Result command_failed(EditorModel& model, std::string message) {
  model.status = message;
  return {false, std::move(message)};
}

uint64_t next_merge_id() {
  static uint64_t id = 0;
  return ++id;
}
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTimeEpsilon = 1e-6;  // times this close name the same instant
constexpr double kFreeGap = 1e-3;      // least key spacing when not snapping, seconds

Result fail(EditorModel& model, std::string message) { return command_failed(model, std::move(message)); }

Result ok(EditorModel& model) {
  model.status.clear();
  return {};
}

bool is_finite(const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

std::vector<Key>& keys_of(Performance& doc, TrackId t) { return doc.timeline.track(t).keys; }
const std::vector<Key>& keys_of(const Performance& doc, TrackId t) { return doc.timeline.track(t).keys; }

bool names_key(const Performance& doc, const KeyRef& k) {
  return k.index >= 0 && static_cast<size_t>(k.index) < keys_of(doc, k.track).size();
}

std::string key_label(const KeyRef& k) {
  return std::string(track_name(k.track)) + " key " + std::to_string(k.index);
}

// Runs an edit through the history and refreshes the model; false when refused.
bool perform(EditorModel& model, std::string_view label, PartMask parts, const History::Edit& edit, uint64_t merge = 0) {
  const bool changed = model.history.perform(model.doc, label, parts, edit, merge);
  if (changed) model.refresh();
  return changed;
}

bool same_key(const Key& a, const Key& b) {
  return std::abs(a.time - b.time) <= kTimeEpsilon && a.poser == b.poser && a.position == b.position && a.yaw == b.yaw &&
         a.interp == b.interp && a.ease.x1 == b.ease.x1 && a.ease.y1 == b.ease.y1 && a.ease.x2 == b.ease.x2 &&
         a.ease.y2 == b.ease.y2 && a.pole == b.pole && a.group == b.group && a.params == b.params;
}

// Handle coordinates as the file keeps them: rounded to 1e-4, so a preset or a dragged
// handle saves 0.58 rather than the float noise of 1 - 0.42 (0.58000004).
float tidy(float v) { return static_cast<float>(std::round(static_cast<double>(v) * 1e4) / 1e4); }
Ease tidy(const Ease& e) {
  const Ease t{tidy(e.x1), tidy(e.y1), tidy(e.x2), tidy(e.y2)};
  // The default ease (what a file without an "ease" field means) stays bit for bit the
  // default, so the file keeps leaving it out.
  const Ease d = Key{}.ease;
  if (t.x1 == tidy(d.x1) && t.y1 == tidy(d.y1) && t.x2 == tidy(d.x2) && t.y2 == tidy(d.y2)) return d;
  return t;
}

size_t insert_sorted(std::vector<Key>& keys, Key key) {
  auto it = std::upper_bound(keys.begin(), keys.end(), key.time, [](double t, const Key& k) { return t < k.time; });
  const size_t at = static_cast<size_t>(it - keys.begin());
  keys.insert(it, std::move(key));
  return at;
}

// Builds a drag of `moving` (ripple adds every key later than the latest of them).
Result make_drag(EditorModel& model, KeyDrag& drag, std::vector<KeyRef> moving, KeyRef anchor, bool ripple) {
  const Performance& doc = model.doc;
  drag = {};
  drag.floor_delta = -kInf;
  double pivot = -kInf;
  for (const KeyRef& k : moving) pivot = std::max(pivot, keys_of(doc, k.track)[static_cast<size_t>(k.index)].time);
  std::set<KeyRef> set(moving.begin(), moving.end());
  if (ripple) {
    for (int ti = 0; ti < kTrackCount; ++ti) {
      const auto& ks = doc.timeline.tracks[static_cast<size_t>(ti)].keys;
      for (size_t i = 0; i < ks.size(); ++i) {
        if (ks[i].time > pivot + kTimeEpsilon) set.insert({static_cast<TrackId>(ti), static_cast<int>(i)});
      }
    }
  }
  drag.moving.assign(set.begin(), set.end());
  drag.anchor = anchor;
  // The offset range that keeps every moving key between its non-moving neighbours, and
  // at or after t = 0. Gaps (a frame or 1 ms) are taken off when the drag is applied.
  double lower = -kInf, upper = kInf;
  for (const KeyRef& k : drag.moving) {
    const auto& ks = keys_of(doc, k.track);
    const double t = ks[static_cast<size_t>(k.index)].time;
    drag.original_times.push_back(t);
    drag.floor_delta = std::max(drag.floor_delta, -t);
    if (k.index > 0 && !set.count({k.track, k.index - 1})) lower = std::max(lower, ks[static_cast<size_t>(k.index) - 1].time - t);
    if (static_cast<size_t>(k.index) + 1 < ks.size() && !set.count({k.track, k.index + 1})) {
      upper = std::min(upper, ks[static_cast<size_t>(k.index) + 1].time - t);
    }
  }
  drag.min_delta = lower;
  drag.max_delta = upper;
  // Jump span times that coincide with a moving key (or lie after the pivot with ripple).
  for (size_t j = 0; j < doc.timeline.jumps.size(); ++j) {
    JumpSpan span = doc.timeline.jumps[j];
    for (int f = 0; f < 4; ++f) {
      const double st = span_field(span, f);
      bool moves = ripple && st > pivot + kTimeEpsilon;
      for (size_t m = 0; m < drag.moving.size() && !moves; ++m) moves = std::abs(drag.original_times[m] - st) <= kTimeEpsilon;
      if (moves) drag.span_times.push_back({j, f, st});
    }
  }
  drag.merge = next_merge_id();
  return ok(model);
}

// Retimes jump j of doc to the flight time its parameters give (when reachable).
bool retime_jump(Performance& doc, size_t j) {
  const JumpSpan span = doc.timeline.jumps[j];
  const JumpStatus st = compute_jump_status(doc, span);
  if (!st.reachable) return false;
  if (std::abs(st.flight_time - (span.landing - span.takeoff)) <= kTimeEpsilon) return false;
  retime_flight(doc, span.takeoff, span.landing, st.flight_time, kTimeEpsilon);
  return true;
}

}  // namespace

// ---- undo / redo ----------------------------------------------------------------------

Result undo(EditorModel& model) {
  if (!model.history.undo(model.doc)) return fail(model, "nothing to undo");
  model.refresh();
  return ok(model);
}

Result redo(EditorModel& model) {
  if (!model.history.redo(model.doc)) return fail(model, "nothing to redo");
  model.refresh();
  return ok(model);
}

// ---- retiming ---------------------------------------------------------------------------

Result begin_key_drag(EditorModel& model, KeyDrag& drag, bool ripple) {
  model.selection.prune(model.doc);
  if (model.selection.keys.empty()) return fail(model, "no keys selected: click a key first");
  const KeyRef anchor = model.selection.active && model.selection.contains(*model.selection.active)
                            ? *model.selection.active
                            : *model.selection.keys.begin();
  return make_drag(model, drag, {model.selection.keys.begin(), model.selection.keys.end()}, anchor, ripple);
}

Result drag_keys(EditorModel& model, const KeyDrag& drag, double delta, bool free) {
  if (!std::isfinite(delta)) return fail(model, "retime: the time offset is not a number");
  if (drag.moving.empty()) return fail(model, "retime: no keys in the drag (call begin_key_drag)");
  for (const KeyRef& k : drag.moving) {
    if (!names_key(model.doc, k)) return fail(model, "retime: the dragged keys changed under the drag; start it again");
  }
  const double gap = free ? kFreeGap : model.view.frame_duration();
  // Keys already closer than the gap may stay where they are (the range always holds 0).
  const double lo0 = std::min(std::max(drag.min_delta + gap, drag.floor_delta), 0.0);
  const double hi = std::max(drag.max_delta - gap, 0.0);
  double d = std::clamp(delta, lo0, hi);
  if (!free) {
    double anchor_t = drag.original_times.front();
    for (size_t i = 0; i < drag.moving.size(); ++i) {
      if (drag.moving[i] == drag.anchor) anchor_t = drag.original_times[i];
    }
    const double frame = model.view.frame_duration();
    const double snapped = model.view.snap(anchor_t + d) - anchor_t;
    if (snapped >= lo0 - kTimeEpsilon && snapped <= hi + kTimeEpsilon) d = snapped;
    else if (snapped > hi && snapped - frame >= lo0) d = snapped - frame;
    else if (snapped < lo0 && snapped + frame <= hi) d = snapped + frame;
  }
  PartMask parts = drag.span_times.empty() ? 0 : kJumpsPart;
  for (const KeyRef& k : drag.moving) parts |= track_part(k.track);
  const std::string label = drag.moving.size() == 1 ? "retime " + key_label(drag.moving.front())
                                                    : "retime " + std::to_string(drag.moving.size()) + " keys";
  perform(model, label, parts, [&](Performance& doc) {
    bool changed = false;
    for (size_t i = 0; i < drag.moving.size(); ++i) {
      Key& k = keys_of(doc, drag.moving[i].track)[static_cast<size_t>(drag.moving[i].index)];
      const double t = drag.original_times[i] + d;
      changed |= k.time != t;
      k.time = t;
    }
    for (const auto& st : drag.span_times) {
      JumpSpan& s = doc.timeline.jumps[st.jump];
      span_field(s, st.field) = st.original + d;
    }
    for (const auto& st : drag.span_times) order_span(doc.timeline.jumps[st.jump]);
    return changed;
  }, drag.merge);
  return ok(model);
}

void end_drag(EditorModel& model) { model.history.end_merge(); }

Result set_key_time(EditorModel& model, const KeyRef& key, double t, bool free) {
  if (!names_key(model.doc, key)) return fail(model, "retime: no such key (" + key_label(key) + ")");
  if (!std::isfinite(t)) return fail(model, "retime: the time is not a number");
  KeyDrag drag;
  make_drag(model, drag, {key}, key, model.ripple);
  const double before = keys_of(model.doc, key.track)[static_cast<size_t>(key.index)].time;
  Result r = drag_keys(model, drag, t - before, free);
  end_drag(model);
  return r;
}

// ---- insert / delete / copy / paste -------------------------------------------------

Result insert_key(EditorModel& model, TrackId track, double t, bool free) {
  if (static_cast<int>(track) >= kTrackCount) return fail(model, "insert key: no such track");
  if (!std::isfinite(t)) return fail(model, "insert key: the time is not a number");
  t = std::max(0.0, model.view.snap(t, free));
  const auto& ks = keys_of(model.doc, track);
  if (key_near(ks, t, 0.5 * model.view.frame_duration()) >= 0) {
    return fail(model, "insert key: " + std::string(track_name(track)) + " already has a key at this frame");
  }
  const TrackValue value = evaluate_track(ks, t, model.doc.g);
  Key key;
  key.time = t;
  key.poser = Poser::manual;
  key.position = value.position;
  key.yaw = value.yaw;
  const int left = find_segment(ks, t);
  if (left >= 0) {
    key.interp = ks[static_cast<size_t>(left)].interp;
    key.ease = ks[static_cast<size_t>(left)].ease;
  } else if (!ks.empty()) {
    key.interp = ks.front().interp == Interp::ballistic ? Interp::bezier : ks.front().interp;
    key.ease = ks.front().ease;
  }
  size_t at = 0;
  perform(model, "insert " + std::string(track_name(track)) + " key", track_part(track), [&](Performance& doc) {
    at = insert_sorted(keys_of(doc, track), key);
    return true;
  });
  model.selection.click({track, static_cast<int>(at)}, false);
  return ok(model);
}

Result delete_selected(EditorModel& model) {
  model.selection.prune(model.doc);
  if (model.selection.keys.empty()) return fail(model, "delete: no keys selected");
  const std::vector<KeyRef> doomed(model.selection.keys.rbegin(), model.selection.keys.rend());
  PartMask parts = 0;
  for (const KeyRef& k : doomed) parts |= track_part(k.track);
  const std::string label = doomed.size() == 1 ? "delete " + key_label(doomed.front()) : "delete " + std::to_string(doomed.size()) + " keys";
  model.selection.clear();
  perform(model, label, parts, [&](Performance& doc) {
    // Highest index first per track, so the remaining indices stay valid.
    for (const KeyRef& k : doomed) {
      auto& ks = keys_of(doc, k.track);
      ks.erase(ks.begin() + k.index);
    }
    return true;
  });
  return ok(model);
}

Result copy_selected(EditorModel& model) {
  model.selection.prune(model.doc);
  if (model.selection.keys.empty()) return fail(model, "copy: no keys selected");
  double earliest = kInf;
  for (const KeyRef& k : model.selection.keys) earliest = std::min(earliest, keys_of(model.doc, k.track)[static_cast<size_t>(k.index)].time);
  model.clipboard.keys.clear();
  for (const KeyRef& k : model.selection.keys) {
    Key key = keys_of(model.doc, k.track)[static_cast<size_t>(k.index)];
    key.time -= earliest;
    model.clipboard.keys.emplace_back(k.track, std::move(key));
  }
  model.status = "copied " + std::to_string(model.clipboard.keys.size()) + " keys";
  return {};
}

Result paste(EditorModel& model, double t, bool free) {
  if (model.clipboard.empty()) return fail(model, "paste: the clipboard is empty (copy keys first)");
  if (!std::isfinite(t)) return fail(model, "paste: the time is not a number");
  t = std::max(0.0, model.view.snap(t, free));
  PartMask parts = 0;
  for (const auto& [track, key] : model.clipboard.keys) parts |= track_part(track);
  const double half_frame = 0.5 * model.view.frame_duration();
  const size_t n = model.clipboard.keys.size();
  perform(model, "paste " + std::to_string(n) + (n == 1 ? " key" : " keys"), parts, [&](Performance& doc) {
    bool changed = false;
    for (const auto& [track, clip] : model.clipboard.keys) {
      Key key = clip;
      key.time += t;
      auto& ks = keys_of(doc, track);
      const int existing = key_near(ks, key.time, half_frame);
      if (existing >= 0) {
        // A key pasted onto an identical one changes nothing (no undo entry, not modified).
        if (same_key(ks[static_cast<size_t>(existing)], key)) continue;
        ks.erase(ks.begin() + existing);
      }
      insert_sorted(ks, std::move(key));
      changed = true;
    }
    return changed;
  });
  model.selection.clear();
  for (const auto& [track, clip] : model.clipboard.keys) {
    const int i = key_near(keys_of(model.doc, track), clip.time + t, kTimeEpsilon);
    if (i >= 0) model.selection.keys.insert({track, i});
  }
  if (!model.selection.keys.empty()) {
    model.selection.active = *model.selection.keys.begin();
    model.selection.track = model.selection.active->track;  // the curve editor follows the pasted keys
  }
  return ok(model);
}

// ---- easing -----------------------------------------------------------------------------

Result apply_preset(EditorModel& model, EasePreset preset) {
  model.selection.prune(model.doc);
  if (model.selection.keys.empty()) return fail(model, "preset: no keys selected");
  const std::vector<KeyRef> keys(model.selection.keys.begin(), model.selection.keys.end());
  PartMask parts = 0;
  for (const KeyRef& k : keys) parts |= track_part(k.track);
  static constexpr const char* kNames[] = {"hold", "linear", "ease-in", "ease-out", "ease-in-out"};
  const bool done = perform(model, std::string("preset ") + kNames[static_cast<int>(preset)], parts, [&](Performance& doc) {
    bool changed = false;
    for (const KeyRef& k : keys) {
      Key& key = keys_of(doc, k.track)[static_cast<size_t>(k.index)];
      if (key.interp == Interp::ballistic) continue;  // a flight follows gravity
      Interp interp = Interp::bezier;
      Ease e = key.ease;
      switch (preset) {
        // A held segment has no timing: the handles go back to the default, which the
        // file leaves out (no stale ease array).
        case EasePreset::hold: interp = Interp::hold, e = Key{}.ease; break;
        case EasePreset::linear: e = Ease::linear(); break;
        case EasePreset::ease_in: e = Ease::ease_in(); break;
        case EasePreset::ease_out: e = Ease::ease_out(); break;
        case EasePreset::ease_in_out: e = Ease::ease_in_out(); break;
      }
      e = tidy(e);
      changed |= interp != key.interp || e.x1 != key.ease.x1 || e.y1 != key.ease.y1 || e.x2 != key.ease.x2 || e.y2 != key.ease.y2;
      key.interp = interp;
      key.ease = e;
    }
    return changed;
  });
  if (!done) {
    bool all_ballistic = true;
    for (const KeyRef& k : keys) all_ballistic &= keys_of(model.doc, k.track)[static_cast<size_t>(k.index)].interp == Interp::ballistic;
    return fail(model, all_ballistic ? "preset: the selected keys start jump flights, which follow gravity (change V0 in the jump panel)"
                                     : std::string("preset: the selected keys already are ") + kNames[static_cast<int>(preset)]);
  }
  return ok(model);
}

Result set_ease(EditorModel& model, const KeyRef& key, const Ease& given, uint64_t merge) {
  if (!names_key(model.doc, key)) return fail(model, "ease: no such key (" + key_label(key) + ")");
  const Ease ease = tidy(given);
  if (!ease.valid() || !std::isfinite(ease.y1) || !std::isfinite(ease.y2)) {
    return fail(model, "ease: handle x must be within [0, 1] and every value finite");
  }
  if (keys_of(model.doc, key.track)[static_cast<size_t>(key.index)].interp == Interp::ballistic) {
    return fail(model, "ease: " + key_label(key) + " starts a jump flight, which follows gravity (change V0 in the jump panel)");
  }
  perform(model, "ease " + key_label(key), track_part(key.track), [&](Performance& doc) {
    Key& k = keys_of(doc, key.track)[static_cast<size_t>(key.index)];
    const bool changed = k.interp != Interp::bezier || k.ease.x1 != ease.x1 || k.ease.y1 != ease.y1 ||
                         k.ease.x2 != ease.x2 || k.ease.y2 != ease.y2;
    k.interp = Interp::bezier;
    k.ease = ease;
    return changed;
  }, merge);
  return ok(model);
}

Result begin_handle_drag(EditorModel& model, HandleDrag& drag, const KeyRef& key, int handle) {
  if (!names_key(model.doc, key)) return fail(model, "handle: no such key (" + key_label(key) + ")");
  if (handle != 1 && handle != 2) return fail(model, "handle: must be 1 (after the key) or 2 (before the next key)");
  const auto& ks = keys_of(model.doc, key.track);
  if (static_cast<size_t>(key.index) + 1 >= ks.size()) return fail(model, "handle: " + key_label(key) + " is the last key; it has no segment to shape");
  const Key& k = ks[static_cast<size_t>(key.index)];
  if (k.interp == Interp::ballistic) return fail(model, "handle: " + key_label(key) + " starts a jump flight, which follows gravity");
  if (k.interp == Interp::hold) return fail(model, "handle: " + key_label(key) + " holds its value; pick a preset to give it handles");
  drag = {key, handle, handle == 1 ? glm::vec2(k.ease.x1, k.ease.y1) : glm::vec2(k.ease.x2, k.ease.y2), next_merge_id()};
  return ok(model);
}

Result drag_handle(EditorModel& model, const HandleDrag& drag, glm::vec2 delta, bool lock_axis) {
  if (!std::isfinite(delta.x) || !std::isfinite(delta.y)) return fail(model, "handle: the offset is not a number");
  if (!names_key(model.doc, drag.key)) return fail(model, "handle: the key is gone; start the drag again");
  if (lock_axis) {
    if (std::abs(delta.x) >= std::abs(delta.y)) delta.y = 0.0f;
    else delta.x = 0.0f;
  }
  glm::vec2 p = drag.original + delta;
  p.x = std::clamp(p.x, 0.0f, 1.0f);
  p.y = std::clamp(p.y, -4.0f, 5.0f);  // far beyond any useful overshoot, but finite
  Ease e = keys_of(model.doc, drag.key.track)[static_cast<size_t>(drag.key.index)].ease;
  if (drag.handle == 1) {
    e.x1 = p.x;
    e.y1 = p.y;
  } else {
    e.x2 = p.x;
    e.y2 = p.y;
  }
  return set_ease(model, drag.key, e, drag.merge);
}

// ---- values -----------------------------------------------------------------------------

Result set_key_value(EditorModel& model, const KeyRef& key, const glm::vec3& position, float yaw, uint64_t merge) {
  if (!names_key(model.doc, key)) return fail(model, "value: no such key (" + key_label(key) + ")");
  if (!is_finite(position) || !std::isfinite(yaw)) return fail(model, "value: every component must be a finite number");
  perform(model, "set " + key_label(key), track_part(key.track), [&](Performance& doc) {
    Key& k = keys_of(doc, key.track)[static_cast<size_t>(key.index)];
    const bool changed = k.position != position || k.yaw != yaw;
    k.position = position;
    k.yaw = yaw;
    return changed;
  }, merge);
  return ok(model);
}

// ---- jumps ------------------------------------------------------------------------------

Result set_jump(EditorModel& model, int jump, const JumpParams& params, uint64_t merge) {
  if (jump < 0 || static_cast<size_t>(jump) >= model.doc.timeline.jumps.size()) {
    return fail(model, "jump: no jump " + std::to_string(jump) + " (the timeline has " + std::to_string(model.doc.timeline.jumps.size()) + ")");
  }
  if (!std::isfinite(params.v0) || !(params.v0 > 0.0f)) return fail(model, "jump: V0 must be a number > 0 m/s");
  const int item = model.doc.timeline.jumps[static_cast<size_t>(jump)].routine_index;
  if (item < 0 || static_cast<size_t>(item) >= model.doc.routine.size()) {
    return fail(model, "jump: jump " + std::to_string(jump) + " names no routine item (regenerate the keys)");
  }
  perform(model, "jump " + std::to_string(jump) + " V0/arc", kAllTracks | kJumpsPart | kRoutinePart, [&](Performance& doc) {
    JumpParams& p = doc.routine[static_cast<size_t>(item)].jump;
    const bool changed = p.v0 != params.v0 || p.high_arc != params.high_arc;
    p = params;
    retime_jump(doc, static_cast<size_t>(jump));
    return changed;
  }, merge);
  const JumpStatus& st = model.jumps[static_cast<size_t>(jump)];
  if (!st.reachable) {
    model.status = "jump " + std::to_string(jump) + ": " + st.problem;
    return {};  // kept and flagged, not refused: the user is still dragging toward a value that works
  }
  return ok(model);
}

Result set_gravity(EditorModel& model, double g, uint64_t merge) {
  if (!std::isfinite(g) || !(g > 0.0)) return fail(model, "gravity: g must be a number > 0 m/s²");
  perform(model, "gravity", kAllTracks | kJumpsPart | kSettingsPart, [&](Performance& doc) {
    const bool changed = doc.g != g;
    doc.g = g;
    for (size_t j = 0; j < doc.timeline.jumps.size(); ++j) retime_jump(doc, j);
    return changed;
  }, merge);
  return ok(model);
}

Result regenerate(EditorModel& model) {
  std::string error;
  const bool done = perform(model, "regenerate keys", kAllTracks | kJumpsPart, [&](Performance& doc) {
    if (auto problem = generate_timeline(doc)) {
      error = problem->message;
      return false;  // History::perform puts the old keys back
    }
    return true;
  });
  if (!done) return fail(model, "regenerate: " + (error.empty() ? std::string("the routine gave no keys") : error));
  model.selection.clear();
  return ok(model);
}

// ---- files ------------------------------------------------------------------------------

Result open_file(EditorModel& model, const std::string& path) {
  PerformanceLoadResult loaded = load_performance(path);
  if (!loaded.ok()) {
    return fail(model, loaded.errors.empty() ? path + ": cannot load" : loaded.errors.front().to_string());
  }
  model.reset(std::move(*loaded.performance), path);
  return ok(model);
}

Result save(EditorModel& model, const std::string& path) {
  const std::string target = path.empty() ? model.path : path;
  if (target.empty()) return fail(model, "save: the document has no file yet; give a file name");
  if (auto error = save_performance(model.doc, target)) return fail(model, "save: " + error->message);
  const bool same_file = target == model.path;
  if (!same_file) discard_autosave(model);
  model.path = target;
  model.saved_revision = model.history.revision();
  model.autosaved_revision = model.saved_revision;
  model.autosave_pending_since = -1.0;
  discard_autosave(model);
  model.status = "saved " + target;
  return {};
}

bool autosave_tick(EditorModel& model, double now) {
  if (model.path.empty() || model.history.revision() == model.autosaved_revision || !model.dirty()) {
    model.autosave_pending_since = -1.0;
    return false;
  }
  if (model.autosave_pending_since < 0.0) model.autosave_pending_since = now;
  if (now - model.autosave_pending_since < model.autosave_interval) return false;
  model.autosave_pending_since = -1.0;
  if (auto error = save_performance(model.doc, model.autosave_path())) {
    model.status = "autosave: " + error->message;
    model.autosave_pending_since = now;  // try again after another interval
    return false;
  }
  model.autosaved_revision = model.history.revision();
  return true;
}

std::string pending_autosave(const EditorModel& model) {
  namespace fs = std::filesystem;
  const std::string autosave = model.autosave_path();
  std::error_code ec;
  if (autosave.empty() || !fs::exists(autosave, ec)) return {};
  if (!fs::exists(model.path, ec)) return autosave;
  const auto a = fs::last_write_time(autosave, ec);
  if (ec) return {};
  const auto f = fs::last_write_time(model.path, ec);
  if (ec) return autosave;
  return a >= f ? autosave : std::string();
}

Result recover_autosave(EditorModel& model) {
  const std::string autosave = pending_autosave(model);
  if (autosave.empty()) return fail(model, "recover: no autosave file newer than " + model.path);
  PerformanceLoadResult loaded = load_performance(autosave);
  if (!loaded.ok()) return fail(model, "recover: " + (loaded.errors.empty() ? autosave : loaded.errors.front().to_string()));
  Performance recovered = std::move(*loaded.performance);
  perform(model, "recover autosave", kWholeDocument, [&](Performance& doc) {
    doc = std::move(recovered);
    return true;
  });
  model.selection.clear();
  model.status = "recovered " + autosave;
  return {};
}

void close_without_saving(EditorModel& model) {
  discard_autosave(model);
  // No later autosave either: the edits were thrown away on purpose.
  model.autosaved_revision = model.history.revision();
  model.autosave_pending_since = -1.0;
}

void discard_autosave(EditorModel& model) {
  const std::string autosave = model.autosave_path();
  std::error_code ec;
  if (autosave.empty()) return;
  std::filesystem::remove(autosave, ec);
  // And what an autosave that was killed half-way left (no later autosave will remove it).
  remove_stale_save_temporaries(autosave);
}

}  // namespace meihua::ui
