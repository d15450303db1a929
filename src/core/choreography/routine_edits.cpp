#include "core/choreography/routine_edits.h"

#include "core/io/performance_io.h"
#include "core/io/performance_io_internal.h"

#include <algorithm>
#include <cmath>
#include <span>

namespace meihua {
namespace {

bool same_ease(const Ease& a, const Ease& b) { return a.x1 == b.x1 && a.y1 == b.y1 && a.x2 == b.x2 && a.y2 == b.y2; }

// The item owning key `k` of track `t`: the last item whose state before it counted at
// most k keys (-1: the start keys).
int owner(const GeneratedRoutine& g, size_t t, size_t k) {
  int item = -1;
  for (size_t i = 0; i + 1 < g.states.size(); ++i) {
    if (g.states[i].keys[t] <= k) item = static_cast<int>(i);
  }
  if (!g.states.empty() && k < g.states[0].keys[t]) return -1;
  return item;
}
size_t first_key(const GeneratedRoutine& g, size_t t, int item) {
  return item < 0 ? 0 : g.states[static_cast<size_t>(item)].keys[t];
}

}  // namespace

Key apply_key_edit(const Key& generated, const KeyEdit& e, double time_scale) {
  Key k = generated;
  k.time += e.dt * time_scale;
  k.position += e.offset;
  k.yaw += e.dyaw;
  if (e.ease) k.ease = *e.ease;
  if (e.interp) k.interp = *e.interp;
  return k;
}

std::optional<Error> generate_routine(const Performance& doc, GeneratedRoutine* out) {
  Performance copy = stage_of(doc);
  copy.routine = doc.routine;
  static const Skeleton skeleton;
  std::vector<ChoreographyState> states;
  if (auto e = generate_timeline(copy, skeleton, &states)) return e;
  out->keys = std::move(copy.timeline);
  out->states = std::move(states);
  return std::nullopt;
}

std::vector<KeyEdit> diff_key_edits(const Performance& doc, const GeneratedRoutine& g,
                                    std::vector<std::string>* unmapped) {
  std::vector<KeyEdit> out;
  if (g.states.size() != doc.routine.size() + 1) return out;
  for (size_t t = 0; t < doc.timeline.tracks.size(); ++t) {
    const auto& cur = doc.timeline.tracks[t].keys;
    const auto& gen = g.keys.tracks[t].keys;
    if (cur.size() != gen.size()) {
      if (unmapped) unmapped->push_back(std::string(track_name(static_cast<TrackId>(t))));
      continue;
    }
    for (size_t k = 0; k < cur.size(); ++k) {
      const Key& a = cur[k];
      const Key& b = gen[k];
      const bool moved = a.time != b.time || a.position != b.position || a.yaw != b.yaw;
      const bool eased = !same_ease(a.ease, b.ease), interp = a.interp != b.interp;
      if (!moved && !eased && !interp) continue;
      KeyEdit e;
      e.track = static_cast<TrackId>(t);
      e.item = owner(g, t, k);
      e.key = static_cast<int>(k - first_key(g, t, e.item));
      e.dt = a.time - b.time;
      e.offset = a.position - b.position;
      e.dyaw = a.yaw - b.yaw;
      if (eased) e.ease = a.ease;
      if (interp) e.interp = a.interp;
      out.push_back(e);
    }
  }
  return out;
}

std::string describe_key_edit(const Performance& doc, const KeyEdit& e) {
  std::string s = std::string(track_name(e.track)) + " key " + std::to_string(e.key) + " of ";
  if (e.item < 0) return s + "the start";
  s += "routine[" + std::to_string(e.item) + "]";
  if (e.item < static_cast<int>(doc.routine.size())) {
    const RoutineItem& it = doc.routine[static_cast<size_t>(e.item)];
    s += " (" + std::string(routine_kind_name(it.kind)) + " " + it.name + ")";
  }
  return s;
}

static bool same_item(const RoutineItem& a, const RoutineItem& b) {
  return a.kind == b.kind && a.name == b.name && a.left_pole == b.left_pole && a.right_pole == b.right_pole &&
         a.beats == b.beats && a.exaggerate == b.exaggerate && a.timing == b.timing && a.jump.v0 == b.jump.v0 && a.jump.high_arc == b.jump.high_arc && a.params == b.params;
}

RoutineChange plan_routine_change(const Performance& doc, const GeneratedRoutine& g,
                                  const std::vector<RoutineItem>& routine) {
  RoutineChange c;
  const auto& old = doc.routine;
  size_t p = 0;
  while (p < old.size() && p < routine.size() && same_item(old[p], routine[p])) ++p;
  size_t s = 0;
  while (s < old.size() - p && s < routine.size() - p && same_item(old[old.size() - 1 - s], routine[routine.size() - 1 - s])) {
    ++s;
  }
  c.first = p;
  c.old_end = old.size() - s;
  c.new_end = routine.size() - s;
  std::vector<std::string> unmapped;
  const std::vector<KeyEdit> edits = diff_key_edits(doc, g, &unmapped);
  for (const KeyEdit& e : edits) {
    if (e.item < static_cast<int>(p)) continue;  // before the change: the keys stay as they are
    if (e.item >= static_cast<int>(c.old_end)) {
      KeyEdit moved = e;
      moved.item = e.item + static_cast<int>(c.new_end) - static_cast<int>(c.old_end);
      c.kept.push_back(moved);
    } else {
      c.dropped.push_back(e);
      c.dropped_text.push_back(describe_key_edit(doc, e));
    }
  }
  for (const std::string& t : unmapped) {
    c.dropped_text.push_back(t + ": keys inserted or deleted by hand after routine[" + std::to_string(p) +
                             "] (regenerated)");
  }
  return c;
}

std::optional<Error> change_routine(Performance& doc, GeneratedRoutine& g, std::vector<RoutineItem> routine,
                                                RoutineChange* report) {
  RoutineChange c = plan_routine_change(doc, g, routine);
  // The unedited generation, regenerated from the first changed item on.
  Performance gen = stage_of(doc);
  gen.routine = routine;
  gen.timeline = g.keys;
  std::vector<ChoreographyState> states = g.states;
  static const Skeleton skeleton;
  if (states.size() == doc.routine.size() + 1) {
    // The states before the change are the same for the new routine; later ones get redone.
    states.resize(routine.size() + 1);
  }
  if (auto e = regenerate_from(gen, skeleton, c.first, &states)) return e;
  // The new document timeline: the current keys before the change, the new ones after
  // with the kept edits re-applied.
  Timeline out;
  const ChoreographyState& cut = states[c.first];
  for (size_t t = 0; t < out.tracks.size(); ++t) {
    const auto& cur = doc.timeline.tracks[t].keys;
    const auto& fresh = gen.timeline.tracks[t].keys;
    const size_t keep = std::min(cut.keys[t], cur.size());
    const bool mapped = doc.timeline.tracks[t].keys.size() == g.keys.tracks[t].keys.size();
    auto& keys = out.tracks[t].keys;
    keys.assign(cur.begin(), cur.begin() + static_cast<std::ptrdiff_t>(mapped ? keep : 0));
    if (!mapped) {
      // Keys inserted or deleted by hand: keep the current keys before the first
      // regenerated one, then the regenerated keys.
      const size_t from = std::min(cut.keys[t], fresh.size());
      const double t_cut = from < fresh.size() ? fresh[from].time : INFINITY;
      for (const Key& k : cur) {
        if (k.time < t_cut - 1e-9) keys.push_back(k);
      }
      keys.insert(keys.end(), fresh.begin() + static_cast<std::ptrdiff_t>(from), fresh.end());
      continue;
    }
    keys.insert(keys.end(), fresh.begin() + static_cast<std::ptrdiff_t>(std::min(cut.keys[t], fresh.size())), fresh.end());
  }
  GeneratedRoutine next{gen.timeline, states};
  std::vector<KeyEdit> applied;
  for (const KeyEdit& e : c.kept) {
    const size_t t = static_cast<size_t>(e.track);
    if (e.item < 0 || static_cast<size_t>(e.item) + 1 >= next.states.size()) continue;
    const size_t k = next.states[static_cast<size_t>(e.item)].keys[t] + static_cast<size_t>(e.key);
    const size_t end = next.states[static_cast<size_t>(e.item) + 1].keys[t];
    auto& keys = out.tracks[t].keys;
    bool ok = k < end && k < keys.size();
    if (ok) {
      const Key edited = apply_key_edit(next.keys.tracks[t].keys[k], e);
      ok = (k == 0 || edited.time > keys[k - 1].time) && (k + 1 >= keys.size() || edited.time < keys[k + 1].time);
      if (ok) keys[k] = edited;
    }
    if (ok) {
      applied.push_back(e);
    } else {
      c.dropped.push_back(e);
      c.dropped_text.push_back(describe_key_edit(doc, e) + " (no longer fits its regenerated item)");
    }
  }
  // Jump spans: the current ones before the change, the regenerated ones after.
  out.jumps.assign(doc.timeline.jumps.begin(),
                   doc.timeline.jumps.begin() + static_cast<std::ptrdiff_t>(std::min(cut.jumps, doc.timeline.jumps.size())));
  out.jumps.insert(out.jumps.end(), gen.timeline.jumps.begin() + static_cast<std::ptrdiff_t>(std::min(cut.jumps, gen.timeline.jumps.size())),
                   gen.timeline.jumps.end());
  doc.routine = std::move(routine);
  doc.timeline = std::move(out);
  g = std::move(next);
  doc.edits = diff_key_edits(doc, g);
  if (report) *report = std::move(c);
  return std::nullopt;
}

std::optional<Error> change_stage(Performance& doc, GeneratedRoutine& g, std::vector<Pole> poles,
                                              int start_left, int start_right, std::vector<std::string>* dropped) {
  std::vector<std::string> unmapped;
  const std::vector<KeyEdit> edits = diff_key_edits(doc, g, &unmapped);
  Performance next = doc;
  next.poles = std::move(poles);
  next.start_left_pole = start_left;
  next.start_right_pole = start_right;
  GeneratedRoutine fresh;
  if (auto e = generate_routine(next, &fresh)) return e;
  next.timeline = fresh.keys;
  for (const KeyEdit& e : edits) {
    const size_t t = static_cast<size_t>(e.track);
    const size_t base = e.item < 0 ? 0 : fresh.states[static_cast<size_t>(e.item)].keys[t];
    const size_t end = e.item < 0 ? fresh.states[0].keys[t] : fresh.states[static_cast<size_t>(e.item) + 1].keys[t];
    const size_t k = base + static_cast<size_t>(e.key);
    auto& keys = next.timeline.tracks[t].keys;
    bool ok = k < end && k < keys.size();
    if (ok) {
      const Key edited = apply_key_edit(keys[k], e);
      ok = (k == 0 || edited.time > keys[k - 1].time) && (k + 1 >= keys.size() || edited.time < keys[k + 1].time);
      if (ok) keys[k] = edited;
    }
    if (!ok && dropped) dropped->push_back(describe_key_edit(doc, e) + " (no longer fits its regenerated item)");
  }
  if (dropped) {
    for (const std::string& t : unmapped) dropped->push_back(t + ": keys inserted or deleted by hand (regenerated)");
  }
  doc = std::move(next);
  g = std::move(fresh);
  doc.edits = diff_key_edits(doc, g);
  return std::nullopt;
}

void append_key_edits_json(std::string& out, const std::vector<KeyEdit>& edits) {
  if (edits.empty()) return;
  out += ",\n  \"edits\": [";
  for (size_t i = 0; i < edits.size(); ++i) {
    const KeyEdit& e = edits[i];
    out += i ? ",\n    {" : "\n    {";
    out += "\"track\": \"" + std::string(track_name(e.track)) + "\", \"item\": " + std::to_string(e.item) +
           ", \"key\": " + std::to_string(e.key);
    if (e.dt != 0.0) out += ", \"dt\": " + format_number(e.dt);
    if (e.offset != glm::vec3(0.0f)) {
      out += ", \"offset\": [" + format_number(e.offset.x) + ", " + format_number(e.offset.y) + ", " +
             format_number(e.offset.z) + "]";
    }
    if (e.dyaw != 0.0f) out += ", \"yaw_deg\": " + format_number(double(e.dyaw) * kRadToDeg);
    if (e.ease) {
      out += ", \"ease\": [" + format_number(e.ease->x1) + ", " + format_number(e.ease->y1) + ", " +
             format_number(e.ease->x2) + ", " + format_number(e.ease->y2) + "]";
    }
    if (e.interp) out += ", \"interp\": \"" + std::string(interp_name(*e.interp)) + "\"";
    out += '}';
  }
  out += "\n  ]";
}

void read_key_edits(const JsonValue& v, const std::string& pointer, Performance& perf,
                    const std::function<void(const std::string&, std::string)>& error) {
  if (!v.is_array()) return error(pointer, "expected an array of key edits");
  auto number = [&](const JsonValue& x, const std::string& p, double* out) {
    const std::optional<double> d = perf_io::read_number(x, p, error);
    if (!d) return false;
    if (std::fabs(*d) > 3.4e38) return error(p, "number out of range for a 32-bit float"), false;
    *out = *d;
    return true;
  };
  // A JSON array of out.size() numbers ("[x, y, z]" names its shape) into `out`; false
  // (and ok false, with the error) when it is not an array of that length. A number that
  // does not read sets ok false.
  auto numbers = [&](const JsonValue& o, const std::string& p, const char* shape, std::span<float> out, bool& ok) {
    if (!o.is_array() || o.size() != out.size()) {
      error(p, std::string("expected ") + shape);
      ok = false;
      return false;
    }
    double d = 0.0;
    for (size_t c = 0; c < out.size(); ++c) {
      ok = number(o[c], p + "/" + std::to_string(c), &d) && ok;
      out[c] = static_cast<float>(d);
    }
    return true;
  };
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string p = pointer + "/" + std::to_string(i);
    const JsonValue e = v[i];
    if (!e.is_object()) {
      error(p, "expected a key edit object {\"track\", \"item\", \"key\", ...}");
      continue;
    }
    KeyEdit edit;
    bool ok = true;
    for (auto it = e.begin(); it != e.end(); ++it) {
      const std::string k(it.key());
      if (k != "track" && k != "item" && k != "key" && k != "dt" && k != "offset" && k != "yaw_deg" && k != "ease" &&
          k != "interp") {
        error(p + "/" + k, "unknown field \"" + k + "\" (known: track, item, key, dt, offset, yaw_deg, ease, interp)");
        ok = false;
      }
    }
    if (!e.find("track").has_value() || !(*e.find("track")).is_string() || !parse_track((*e.find("track")).get<std::string>())) {
      error(e.find("track").has_value() ? p + "/track" : p, "expected \"track\": a track name (pelvis, left_foot, ...)");
      ok = false;
    } else {
      edit.track = *parse_track((*e.find("track")).get<std::string>());
    }
    for (const char* f : {"item", "key"}) {
      if (!e.find(f).has_value() || !(*e.find(f)).is_number_integer()) {
        error(e.find(f).has_value() ? p + "/" + f : p, std::string("expected \"") + f + "\": an integer");
        ok = false;
        continue;
      }
      const int64_t n = (*e.find(f)).get<int64_t>();
      if (std::string(f) == "item") {
        if (n < -1 || n >= static_cast<int64_t>(perf.routine.size())) {
          error(p + "/item", "item " + std::to_string(n) + " is outside the routine (-1 for the start, or 0 to " +
                                 std::to_string(static_cast<int64_t>(perf.routine.size()) - 1) + ")");
          ok = false;
        } else {
          edit.item = static_cast<int>(n);
        }
      } else if (n < 0 || n > 1000000) {
        error(p + "/key", "key must be 0 to 1000000, got " + std::to_string(n));
        ok = false;
      } else {
        edit.key = static_cast<int>(n);
      }
    }
    double d = 0.0;
    if (e.find("dt").has_value()) ok = number((*e.find("dt")), p + "/dt", &edit.dt) && ok;
    if (e.find("yaw_deg").has_value()) {
      ok = number((*e.find("yaw_deg")), p + "/yaw_deg", &d) && ok;
      edit.dyaw = static_cast<float>(d / kRadToDeg);
    }
    if (e.find("offset").has_value()) {
      float o[3] = {};
      if (numbers(*e.find("offset"), p + "/offset", "[x, y, z]", o, ok)) edit.offset = glm::vec3(o[0], o[1], o[2]);
    }
    if (e.find("ease").has_value()) {
      float h[4] = {};
      if (numbers(*e.find("ease"), p + "/ease", "[x1, y1, x2, y2]", h, ok)) {
        if (h[0] < 0 || h[0] > 1 || h[2] < 0 || h[2] > 1) {
          error(p + "/ease", "x1 and x2 must be in [0, 1]");
          ok = false;
        }
        edit.ease = Ease{h[0], h[1], h[2], h[3]};
      }
    }
    if (e.find("interp").has_value()) {
      const JsonValue o = (*e.find("interp"));
      const auto interp = o.is_string() ? parse_interp(o.get<std::string>()) : std::nullopt;
      if (!interp) {
        error(p + "/interp", "expected \"bezier\", \"hold\" or \"ballistic\"");
        ok = false;
      } else {
        edit.interp = *interp;
      }
    }
    if (ok) perf.edits.push_back(edit);
  }
}

}  // namespace meihua
