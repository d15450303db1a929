#include "ui/routine_commands.h"

#include "ui/model_caches.h"

#include "core/choreography/choreography.h"
#include "core/choreography/routine_edits.h"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdio>
#include <cstring>

namespace meihua::ui {
namespace {

Result fail(EditorModel& model, std::string message) {
  model.status = message;
  return {false, std::move(message)};
}

constexpr PartMask kRoutineEdit = kAllTracks | kJumpsPart | kRoutinePart;
constexpr PartMask kStageEdit = kAllTracks | kJumpsPart | kRoutinePart | kSettingsPart;

// The longest prefix of doc's routine that generates, as a document of its own: doc
// with the routine cut there (its timeline is that prefix's: an infeasible item and the
// items after it have no keys), and its generation in *g. False when not even the start
// generates (an empty stage): *g is then empty.
bool feasible_prefix(const Performance& doc, Performance* prefix, GeneratedRoutine* g) {
  *prefix = doc;
  while (true) {
    *g = {};
    const auto e = generate_routine(*prefix, g);
    if (!e) return true;
    if (e->routine_index() < 0 || static_cast<size_t>(e->routine_index()) >= prefix->routine.size()) {
      *g = {};
      return false;
    }
    prefix->routine.resize(static_cast<size_t>(e->routine_index()));
  }
}

// feasible_prefix of model.doc, from the cache when it knows the current state.
bool current_prefix(const EditorModel& model, Performance* prefix, GeneratedRoutine* g) {
  GenerationCache& c = model.caches.get().generation;
  if (c.valid && c.model == &model && c.epoch == model.epoch && c.revision == model.history.revision() &&
      c.prefix <= model.doc.routine.size()) {
    *prefix = model.doc;
    prefix->routine.resize(c.prefix);
    *g = std::move(c.g);
    c.valid = false;
    return true;
  }
  c.valid = false;
  return feasible_prefix(model.doc, prefix, g);
}
void remember(const EditorModel& model, size_t prefix, GeneratedRoutine g) {
  GenerationCache& c = model.caches.get().generation;
  c.model = &model;
  c.epoch = model.epoch;
  c.revision = model.history.revision();
  c.prefix = prefix;
  c.g = std::move(g);
  c.valid = true;
}

// After a routine or stage edit went in: remembers its generation (`prefix` items
// generate), refreshes the model, and says in the status which hand edits it dropped and,
// when the routine no longer generates to its end (`truncated`), which item cannot be
// generated and its fix.
void report_change(EditorModel& model, size_t prefix, GeneratedRoutine g, const std::string& dropped, bool truncated) {
  if (!g.states.empty()) remember(model, prefix, std::move(g));
  model.refresh();
  model.status = dropped.empty() ? "" : "dropped hand edits: " + dropped;
  if (const ItemProblem p = truncated ? first_problem(model.doc, model.doc.routine) : ItemProblem{}; p.index >= 0) {
    model.status += (model.status.empty() ? "" : "; ") + ("routine[" + std::to_string(p.index) + "] cannot be generated: " +
                                                           (p.fix.empty() ? p.reason : p.fix));
  }
}

// Changes `cur` (a feasible prefix document, generation g) to the longest generating
// prefix of `routine`, then gives it the whole of `routine`: the items from the first
// one that does not generate on are kept, without keys (the routine panel shows them in
// red). Error only when even the items before the change cannot be kept.
std::optional<Error> change_to_prefix(Performance& cur, GeneratedRoutine& g, const std::vector<RoutineItem>& routine,
                                                  RoutineChange* report, bool* truncated) {
  std::vector<RoutineItem> target = routine;
  *truncated = false;
  while (true) {
    auto e = change_routine(cur, g, target, report);
    if (!e) break;
    if (e->routine_index() < 0 || static_cast<size_t>(e->routine_index()) >= target.size()) return e;
    target.resize(static_cast<size_t>(e->routine_index()));
    *truncated = true;
  }
  cur.routine = routine;
  return std::nullopt;
}

// Changes the routine keeping the hand edits; the status lists what was dropped.
Result change(EditorModel& model, std::vector<RoutineItem> routine, std::string_view label, uint64_t merge = 0) {
  std::string error, dropped;
  bool truncated = false;
  Performance cur;
  GeneratedRoutine g;
  const bool standing = current_prefix(model, &cur, &g);
  size_t prefix = 0;
  const bool done = model.history.perform(model.doc, label, kRoutineEdit, [&](Performance& doc) {
    if (!standing) {
      // Not even the start generates (a stage with no poles yet): keys from scratch.
      cur = doc;
      g = {};
    }
    RoutineChange report;
    if (auto e = change_to_prefix(cur, g, routine, &report, &truncated)) {
      const ItemProblem p = first_problem(doc, routine);
      error = e->message + (p.fix.empty() ? "" : " - " + p.fix);
      return false;
    }
    for (const std::string& d : report.dropped_text) dropped += (dropped.empty() ? "" : "; ") + d;
    prefix = g.states.empty() ? 0 : g.states.size() - 1;
    doc = std::move(cur);
    return true;
  }, merge);
  if (!done) return fail(model, error.empty() ? std::string(label) + ": nothing changed" : error);
  report_change(model, prefix, std::move(g), dropped, truncated);
  return {};
}

Result change_poles(EditorModel& model, std::vector<Pole> poles, int start_left, int start_right,
                    std::string_view label, uint64_t merge) {
  if (std::string o = overlap_problem(poles); !o.empty()) return fail(model, std::string(label) + ": " + o);
  std::string error, dropped_text;
  bool truncated = false;
  Performance known;
  GeneratedRoutine known_g;
  const bool standing = current_prefix(model, &known, &known_g);
  GeneratedRoutine result_g;
  const bool done = model.history.perform(model.doc, label, kStageEdit, [&](Performance& doc) {
    const std::vector<RoutineItem> routine = doc.routine;
    if (standing && known.routine.size() == routine.size()) {
      // The whole routine stands now: try it on the new stage as it is (one generation).
      Performance cur = known;
      GeneratedRoutine g = known_g;
      std::vector<std::string> dropped;
      if (!change_stage(cur, g, poles, start_left, start_right, &dropped)) {
        for (const std::string& d : dropped) dropped_text += (dropped_text.empty() ? "" : "; ") + d;
        result_g = std::move(g);
        doc = std::move(cur);
        return true;
      }
    }
    // How much of the routine generates on the new stage.
    Performance next = doc;
    next.poles = poles;
    next.start_left_pole = start_left;
    next.start_right_pole = start_right;
    Performance next_prefix;
    GeneratedRoutine ng;
    if (!feasible_prefix(next, &next_prefix, &ng)) {
      error = "the performer cannot start there";
      return false;
    }
    const size_t k = next_prefix.routine.size();
    truncated = k < routine.size();
    Performance cur = known;
    GeneratedRoutine g = known_g;
    std::vector<std::string> dropped;
    if (standing) {
      const std::vector<RoutineItem> shorter(routine.begin(), routine.begin() + static_cast<std::ptrdiff_t>(std::min(k, cur.routine.size())));
      RoutineChange cut;
      if (shorter.size() < cur.routine.size()) {
        if (auto e = change_routine(cur, g, shorter, &cut)) {
          error = e->message;
          return false;
        }
        dropped = cut.dropped_text;
      }
      if (auto e = change_stage(cur, g, poles, start_left, start_right, &dropped)) {
        error = e->message;
        return false;
      }
    } else {
      // Nothing stood before (an empty stage): generate afresh.
      cur = next;
      cur.routine.clear();
      cur.edits.clear();
      if (auto e = generate_routine(cur, &g)) {
        error = e->message;
        return false;
      }
      cur.timeline = g.keys;
    }
    if (cur.routine.size() < k) {
      // The new stage lets more items generate than before.
      RoutineChange more;
      if (auto e = change_routine(cur, g, std::vector<RoutineItem>(routine.begin(), routine.begin() + static_cast<std::ptrdiff_t>(k)), &more)) {
        error = e->message;
        return false;
      }
      dropped.insert(dropped.end(), more.dropped_text.begin(), more.dropped_text.end());
    }
    cur.routine = routine;
    for (const std::string& d : dropped) dropped_text += (dropped_text.empty() ? "" : "; ") + d;
    result_g = std::move(g);
    doc = std::move(cur);
    return true;
  }, merge);
  if (!done) return fail(model, error.empty() ? std::string(label) + ": nothing changed" : std::string(label) + ": " + error);
  const size_t prefix = result_g.states.empty() ? 0 : result_g.states.size() - 1;
  report_change(model, prefix, std::move(result_g), dropped_text, truncated);
  return {};
}

const Pole* find(const std::vector<Pole>& poles, int id) {
  for (const Pole& p : poles) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

}  // namespace

Result insert_routine_item(EditorModel& model, size_t at, const RoutineItem& item) {
  std::vector<RoutineItem> r = model.doc.routine;
  if (at > r.size()) return fail(model, "insert: position " + std::to_string(at) + " is past the routine's end");
  r.insert(r.begin() + static_cast<std::ptrdiff_t>(at), item);
  return change(model, std::move(r), "insert routine item");
}

Result delete_routine_item(EditorModel& model, size_t index) {
  std::vector<RoutineItem> r = model.doc.routine;
  if (index >= r.size()) return fail(model, "delete: no routine item " + std::to_string(index));
  r.erase(r.begin() + static_cast<std::ptrdiff_t>(index));
  return change(model, std::move(r), "delete routine item");
}

Result duplicate_routine_item(EditorModel& model, size_t index) {
  std::vector<RoutineItem> r = model.doc.routine;
  if (index >= r.size()) return fail(model, "duplicate: no routine item " + std::to_string(index));
  r.insert(r.begin() + static_cast<std::ptrdiff_t>(index) + 1, r[index]);
  return change(model, std::move(r), "duplicate routine item");
}

Result move_routine_item(EditorModel& model, size_t from, size_t to) {
  std::vector<RoutineItem> r = model.doc.routine;
  if (from >= r.size() || to >= r.size()) return fail(model, "move: no such routine item");
  if (from == to) return fail(model, "move: the item is already there");
  const RoutineItem item = r[from];
  r.erase(r.begin() + static_cast<std::ptrdiff_t>(from));
  r.insert(r.begin() + static_cast<std::ptrdiff_t>(to), item);
  return change(model, std::move(r), "reorder routine");
}

Result set_routine_item(EditorModel& model, size_t index, const RoutineItem& item, uint64_t merge) {
  std::vector<RoutineItem> r = model.doc.routine;
  if (index >= r.size()) return fail(model, "edit: no routine item " + std::to_string(index));
  r[index] = item;
  return change(model, std::move(r), "edit routine item", merge);
}

Result set_routine(EditorModel& model, std::vector<RoutineItem> routine, std::string_view label) {
  return change(model, std::move(routine), label);
}

std::string edits_dropped_by(const EditorModel& model, const std::vector<RoutineItem>& routine) {
  GeneratedRoutine g;
  Performance prefix;
  const GenerationCache& cached = model.caches.get().generation;
  if (cached.valid && cached.model == &model && cached.epoch == model.epoch && cached.revision == model.history.revision() &&
      cached.prefix == model.doc.routine.size()) {
    g = cached.g;  // what the last command generated (a copy: the cache stays)
  } else if (!feasible_prefix(model.doc, &prefix, &g) || prefix.routine.size() != model.doc.routine.size()) {
    return "";
  }
  const RoutineChange c = plan_routine_change(model.doc, g, routine);
  std::string out;
  for (const std::string& d : c.dropped_text) out += (out.empty() ? "" : "\n") + d;
  return out;
}

std::vector<std::string> hand_edits_of_item(const EditorModel& model, size_t index) {
  std::vector<std::string> out;
  Performance prefix;
  GeneratedRoutine g;
  const GenerationCache& cached = model.caches.get().generation;
  if (cached.valid && cached.model == &model && cached.epoch == model.epoch && cached.revision == model.history.revision() &&
      cached.prefix <= model.doc.routine.size()) {
    prefix = model.doc;
    prefix.routine.resize(cached.prefix);
    g = cached.g;
  } else if (!feasible_prefix(model.doc, &prefix, &g)) {
    return out;
  }
  if (index >= prefix.routine.size()) return out;
  for (const KeyEdit& e : diff_key_edits(prefix, g)) {
    if (e.item == static_cast<int>(index)) out.push_back(describe_key_edit(prefix, e));
  }
  return out;
}

ItemProblem current_problem(const EditorModel& model) {
  const GenerationCache& c = model.caches.get().generation;
  if (c.valid && c.model == &model && c.epoch == model.epoch && c.revision == model.history.revision() &&
      c.prefix == model.doc.routine.size()) {
    return {};  // the last command generated every item
  }
  return first_problem(model.doc, model.doc.routine);
}

ItemProblem first_problem(const Performance& doc, const std::vector<RoutineItem>& routine) {
  ItemProblem p;
  Performance copy = stage_of(doc);
  copy.routine = routine;
  const auto err = generate_timeline(copy);
  if (!err) return p;
  p.index = err->routine_index();
  p.reason = err->message;
  const std::string& m = err->message;
  if (const size_t at = m.find("least v0 "); at != std::string::npos) {
    p.fix = "raise V0 to " + m.substr(at + 9, m.find(" m/s", at) - at - 9) + " m/s or pick a nearer pole";
  } else if (m.find("unknown pole") != std::string::npos) {
    p.fix = "the pole no longer exists: pick another target pole";
  } else if (m.find("out of reach") != std::string::npos || m.find("in reach") != std::string::npos ||
             m.find("too far apart") != std::string::npos || m.find("of its length") != std::string::npos) {
    // The pole named in the message, if any: "(target pole 7)" or "pole 7 is out of reach".
    std::string pole;
    for (const char* key : {"target pole ", "pole "}) {
      if (const size_t k = m.find(key); k != std::string::npos) {
        size_t end = k + std::strlen(key);
        while (end < m.size() && std::isdigit(static_cast<unsigned char>(m[end]))) ++end;
        if (end > k + std::strlen(key)) {
          pole = m.substr(k + std::strlen(key), end - k - std::strlen(key));
          break;
        }
      }
    }
    p.fix = "a step beyond the leg's reach: pick a nearer pole" + (pole.empty() ? std::string() : ", move pole " + pole + " closer") +
            ", or jump there instead";
  } else if (m.find("moves both feet") != std::string::npos) {
    p.fix = "use a jump to change both poles";
  }
  return p;
}

std::string overlap_problem(const std::vector<Pole>& poles) {
  for (size_t a = 0; a < poles.size(); ++a) {
    for (size_t b = a + 1; b < poles.size(); ++b) {
      const float d = glm::length(poles[a].ground - poles[b].ground);
      if (d <= poles[a].radius + poles[b].radius) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "poles %d and %d would overlap (%.2f m apart, radii %.2f + %.2f m)", poles[a].id,
                      poles[b].id, d, poles[a].radius, poles[b].radius);
        return buf;
      }
    }
  }
  return "";
}

Result add_pole(EditorModel& model, glm::vec2 at, float height, float radius, int* id) {
  if (!std::isfinite(at.x) || !std::isfinite(at.y) || !(height > 0.0f) || !(radius > 0.0f) || height > 20.0f ||
      radius > 2.0f) {
    return fail(model, "add pole: needs a finite place, height in (0, 20] m and radius in (0, 2] m");
  }
  std::vector<Pole> poles = model.doc.poles;
  int next = 0;
  for (const Pole& p : poles) next = std::max(next, p.id + 1);
  Pole p;
  p.id = next;
  p.ground = at;
  p.height = height;
  p.radius = radius;
  poles.push_back(p);
  int l = model.doc.start_left_pole, r = model.doc.start_right_pole;
  if (!model.doc.find_pole(l)) l = next;  // an empty stage: the performer starts on the first pole
  if (!model.doc.find_pole(r)) r = next;
  const Result res = change_poles(model, std::move(poles), l, r, "add pole", 0);
  if (res && id) *id = next;
  return res;
}

Result move_pole(EditorModel& model, int id, glm::vec2 at, uint64_t merge) {
  std::vector<Pole> poles = model.doc.poles;
  auto it = std::find_if(poles.begin(), poles.end(), [&](const Pole& p) { return p.id == id; });
  if (it == poles.end()) return fail(model, "move pole: no pole " + std::to_string(id));
  if (!std::isfinite(at.x) || !std::isfinite(at.y)) return fail(model, "move pole: the place must be finite");
  it->ground = at;
  return change_poles(model, std::move(poles), model.doc.start_left_pole, model.doc.start_right_pole, "move pole", merge);
}

Result set_pole_size(EditorModel& model, int id, float height, float radius, uint64_t merge) {
  std::vector<Pole> poles = model.doc.poles;
  auto it = std::find_if(poles.begin(), poles.end(), [&](const Pole& p) { return p.id == id; });
  if (it == poles.end()) return fail(model, "pole size: no pole " + std::to_string(id));
  if (!(height > 0.0f) || !(radius > 0.0f) || height > 20.0f || radius > 2.0f) {
    return fail(model, "pole size: height in (0, 20] m and radius in (0, 2] m");
  }
  it->height = height;
  it->radius = radius;
  return change_poles(model, std::move(poles), model.doc.start_left_pole, model.doc.start_right_pole, "pole size", merge);
}

std::string pole_users(const Performance& doc, int id) {
  std::string out;
  if (doc.start_left_pole == id || doc.start_right_pole == id) out = "start";
  GeneratedRoutine g;
  const bool generated = !generate_routine(doc, &g);
  for (size_t i = 0; i < doc.routine.size(); ++i) {
    const RoutineItem& it = doc.routine[i];
    bool uses = it.left_pole == id || it.right_pole == id;
    if (generated && i + 1 < g.states.size()) {
      for (const FootState& f : g.states[i + 1].pose.feet) uses = uses || f.pole == id;
    }
    if (uses) {
      out += (out.empty() ? "" : ", ") + ("routine[" + std::to_string(i) + "] (" +
                                          std::string(routine_kind_name(it.kind)) + " " + it.name + ")");
    }
  }
  return out;
}

Result delete_pole(EditorModel& model, int id, bool remove_users) {
  const Pole* p = find(model.doc.poles, id);
  if (!p) return fail(model, "delete pole: no pole " + std::to_string(id));
  const std::string users = pole_users(model.doc, id);
  if (!users.empty() && (!remove_users || users.rfind("start", 0) == 0)) {
    return fail(model, "delete pole " + std::to_string(id) + ": used by " + users +
                           (users.rfind("start", 0) == 0 ? " (move the start first)" : " (delete those items too?)"));
  }
  std::vector<Pole> poles;
  for (const Pole& q : model.doc.poles) {
    if (q.id != id) poles.push_back(q);
  }
  if (!users.empty()) {
    // Remove the items naming the pole first (one edit each way keeps it simple to undo:
    // the routine and the stage change together).
    std::vector<RoutineItem> routine;
    for (const RoutineItem& it : model.doc.routine) {
      if (it.left_pole != id && it.right_pole != id) routine.push_back(it);
    }
    std::string error;
    const bool done = model.history.perform(model.doc, "delete pole", kStageEdit, [&](Performance& doc) {
      Performance next = doc;
      next.poles = poles;
      next.routine = routine;
      if (auto e = generate_timeline(next)) {
        error = e->message;
        return false;
      }
      next.edits.clear();
      doc = std::move(next);
      return true;
    });
    if (!done) return fail(model, "delete pole " + std::to_string(id) + ": the rest does not generate: " + error);
    model.refresh();
    model.status = "deleted pole " + std::to_string(id) + " and the items standing on it (hand edits regenerated)";
    return {};
  }
  return change_poles(model, std::move(poles), model.doc.start_left_pole, model.doc.start_right_pole, "delete pole", 0);
}

RouteResult plan_route_at(const EditorModel& model, size_t first, RouteStance to, double max_v0) {
  RouteResult r;
  r.bad_request = true;
  Performance prefix;
  GeneratedRoutine g;
  if (!feasible_prefix(model.doc, &prefix, &g) || g.states.empty()) {
    r.error = "the performer cannot stand on the stage yet: add poles first";
    return r;
  }
  if (first > prefix.routine.size()) {
    r.error = "routine[" + std::to_string(prefix.routine.size()) + "] cannot be generated: fix it before planning from later on";
    return r;
  }
  const PoseState& at = g.states[first].pose;
  RouteRequest rq;
  rq.from = {at.feet[0].pole, at.feet[1].pole};
  rq.start_yaw = at.yaw;
  rq.to = to;
  rq.max_v0 = max_v0;
  Performance stage = model.doc;
  stage.routine.clear();
  rq.stage = &stage;
  return plan_route(rq);
}

RouteResult plan_route_from_end(const EditorModel& model, RouteStance to, double max_v0) {
  Performance prefix;
  GeneratedRoutine g;
  const size_t end = feasible_prefix(model.doc, &prefix, &g) ? prefix.routine.size() : 0;
  if (end < model.doc.routine.size()) {
    RouteResult r;
    r.bad_request = true;
    r.error = "routine[" + std::to_string(end) + "] cannot be generated: fix it before planning a route";
    return r;
  }
  return plan_route_at(model, end, to, max_v0);
}

RouteStance route_start_at(const EditorModel& model, size_t first) {
  Performance prefix;
  GeneratedRoutine g;
  if (!feasible_prefix(model.doc, &prefix, &g) || first >= g.states.size()) return {};
  const PoseState& at = g.states[first].pose;
  return {at.feet[0].pole, at.feet[1].pole};
}

Result append_route(EditorModel& model, const RouteResult& plan) {
  return replace_with_route(model, model.doc.routine.size(), model.doc.routine.size(), plan);
}

Result replace_with_route(EditorModel& model, size_t first, size_t end, const RouteResult& plan) {
  if (!plan.feasible) return fail(model, "route: " + (plan.error ? plan.error->message : std::string("no plan")));
  if (plan.moves.empty()) return fail(model, "route: already there");
  if (first > end || end > model.doc.routine.size()) return fail(model, "route: no such routine items to replace");
  std::vector<RoutineItem> r = model.doc.routine;
  r.erase(r.begin() + static_cast<std::ptrdiff_t>(first), r.begin() + static_cast<std::ptrdiff_t>(end));
  std::vector<RoutineItem> planned;
  for (const RouteMove& m : plan.moves) planned.push_back(m.item);
  r.insert(r.begin() + static_cast<std::ptrdiff_t>(first), planned.begin(), planned.end());
  return change(model, std::move(r), first == end ? "append planned route" : "replace items with planned route");
}

Result delete_pole_keep_items(EditorModel& model, int id) {
  if (!find(model.doc.poles, id)) return fail(model, "delete pole: no pole " + std::to_string(id));
  if (model.doc.start_left_pole == id || model.doc.start_right_pole == id) {
    return fail(model, "delete pole " + std::to_string(id) + ": the performer starts on it (move the start first)");
  }
  std::vector<Pole> poles;
  for (const Pole& q : model.doc.poles) {
    if (q.id != id) poles.push_back(q);
  }
  return change_poles(model, std::move(poles), model.doc.start_left_pole, model.doc.start_right_pole, "delete pole", 0);
}

}  // namespace meihua::ui
