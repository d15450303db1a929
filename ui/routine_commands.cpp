#include "ui/routine_commands.h"

#include "core/choreography.h"
#include "core/routine_edits.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {

Result fail(EditorModel& model, std::string message) {
  model.status = message;
  return {false, std::move(message)};
}

constexpr PartMask kRoutineEdit = kAllTracks | kJumpsPart | kRoutinePart;
constexpr PartMask kStageEdit = kAllTracks | kJumpsPart | kRoutinePart | kSettingsPart;

// Changes the routine keeping the hand edits; the status lists what was dropped.
Result change(EditorModel& model, std::vector<RoutineItem> routine, std::string_view label, uint64_t merge = 0) {
  std::string error, dropped;
  const bool done = model.history.perform(model.doc, label, kRoutineEdit, [&](Performance& doc) {
    GeneratedRoutine g;
    if (auto e = generate_routine(doc, &g)) {
      // The current routine does not generate (a file edited elsewhere): start afresh.
      g = {};
    }
    RoutineChange report;
    if (auto e = change_routine(doc, g, routine, &report)) {
      const ItemProblem p = first_problem(doc, routine);
      error = e->message + (p.fix.empty() ? "" : " - " + p.fix);
      return false;
    }
    for (const std::string& d : report.dropped_text) dropped += (dropped.empty() ? "" : "; ") + d;
    return true;
  }, merge);
  if (!done) return fail(model, error.empty() ? std::string(label) + ": nothing changed" : error);
  model.refresh();
  model.status = dropped.empty() ? "" : "dropped hand edits: " + dropped;
  return {};
}

Result change_poles(EditorModel& model, std::vector<Pole> poles, int start_left, int start_right,
                    std::string_view label, uint64_t merge) {
  if (std::string o = overlap_problem(poles); !o.empty()) return fail(model, std::string(label) + ": " + o);
  std::string error, dropped_text;
  const bool done = model.history.perform(model.doc, label, kStageEdit, [&](Performance& doc) {
    GeneratedRoutine g;
    if (generate_routine(doc, &g)) g = {};
    std::vector<std::string> dropped;
    if (auto e = change_stage(doc, g, poles, start_left, start_right, &dropped)) {
      error = e->message;
      return false;
    }
    for (const std::string& d : dropped) dropped_text += (dropped_text.empty() ? "" : "; ") + d;
    return true;
  }, merge);
  if (!done) return fail(model, error.empty() ? std::string(label) + ": nothing changed" : std::string(label) + ": " + error);
  model.refresh();
  model.status = dropped_text.empty() ? "" : "dropped hand edits: " + dropped_text;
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
  if (generate_routine(model.doc, &g)) return "";
  const RoutineChange c = plan_routine_change(model.doc, g, routine);
  std::string out;
  for (const std::string& d : c.dropped_text) out += (out.empty() ? "" : "\n") + d;
  return out;
}

ItemProblem first_problem(const Performance& doc, const std::vector<RoutineItem>& routine) {
  ItemProblem p;
  Performance copy = stage_of(doc);
  copy.routine = routine;
  const auto err = generate_timeline(copy);
  if (!err) return p;
  p.index = err->routine_index;
  p.reason = err->message;
  const std::string& m = err->message;
  if (const size_t at = m.find("least v0 "); at != std::string::npos) {
    p.fix = "raise V0 to " + m.substr(at + 9, m.find(" m/s", at) - at - 9) + " m/s or pick a nearer pole";
  } else if (m.find("unknown pole") != std::string::npos) {
    p.fix = "the pole no longer exists: pick another target pole";
  } else if (m.find("out of reach") != std::string::npos || m.find("too far apart") != std::string::npos) {
    p.fix = "beyond the leg's reach: pick a nearer pole, move the pole closer, or jump instead";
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

RouteResult plan_route_from_end(const EditorModel& model, RouteStance to, double max_v0) {
  RouteRequest rq;
  rq.stage = &model.doc;
  GeneratedRoutine g;
  if (generate_routine(model.doc, &g) || g.states.empty()) {
    RouteResult r;
    r.bad_request = true;
    r.error = "the routine does not generate: fix it before planning a route";
    return r;
  }
  const PoseState& end = g.states.back().pose;
  rq.from = {end.feet[0].pole, end.feet[1].pole};
  rq.start_yaw = end.yaw;
  rq.to = to;
  rq.max_v0 = max_v0;
  // Plans on the stage as it stands at the routine's end: a stage whose start is there.
  Performance stage = model.doc;
  stage.routine.clear();
  rq.stage = &stage;
  return plan_route(rq);
}

Result append_route(EditorModel& model, const RouteResult& plan) {
  if (!plan.feasible) return fail(model, "route: " + plan.error);
  if (plan.moves.empty()) return fail(model, "route: already there");
  std::vector<RoutineItem> r = model.doc.routine;
  for (const RouteMove& m : plan.moves) r.push_back(m.item);
  return change(model, std::move(r), "append planned route");
}

}  // namespace meihua::ui
