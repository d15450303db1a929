#include "ui/direct_state.h"

#include <algorithm>
#include <cstdio>

namespace meihua::ui {

void DirectState::select_item(int index, bool extend) {
  if (index < 0) {
    item_first = item_last = -1;
    return;
  }
  if (extend && has_items()) {
    item_first = std::min(item_first, index);
    item_last = std::max(item_last, index);
  } else {
    item_first = item_last = index;
  }
}

void DirectState::prune(const Performance& doc) {
  const int n = static_cast<int>(doc.routine.size());
  if (item_first >= n) item_first = item_last = n - 1;
  if (item_last >= n) item_last = n - 1;
  if (item_first < 0) item_first = item_last = -1;
  if (selected_pole >= 0 && !doc.find_pole(selected_pole)) selected_pole = -1;
  if (confirm_delete >= 0 && !doc.find_pole(confirm_delete)) confirm_delete = -1;
  if (pick == PolePick::item_poles && (!has_items() || doc.routine[static_cast<size_t>(item_first)].kind == RoutineItem::Kind::gesture)) {
    pick = PolePick::none;
  }
}

Result start_pole_pick(EditorModel& model, DirectState& s, PolePick what) {
  s.pick_left = -1;
  if (what == PolePick::item_poles) {
    if (!s.has_items() || static_cast<size_t>(s.item_first) >= model.doc.routine.size()) {
      s.pick = PolePick::none;
      model.status = "pick poles: select a routine item first";
      return {false, model.status};
    }
    if (model.doc.routine[static_cast<size_t>(s.item_first)].kind == RoutineItem::Kind::gesture) {
      s.pick = PolePick::none;
      model.status = "pick poles: a gesture stands where the body is";
      return {false, model.status};
    }
    s.pick = what;
    model.status = "click the pole for the left foot of routine[" + std::to_string(s.item_first) + "] (Esc: cancel)";
    return {};
  }
  if (what == PolePick::route_goal) {
    if (model.doc.poles.empty()) {
      s.pick = PolePick::none;
      model.status = "plan route: the stage has no poles";
      return {false, model.status};
    }
    s.pick = what;
    model.status = "plan route: click the goal pole for the left foot (Esc: cancel)";
    return {};
  }
  s.pick = PolePick::none;
  return {};
}

Result pick_pole_click(EditorModel& model, DirectState& s, int id) {
  if (!model.doc.find_pole(id)) {
    model.status = "no pole " + std::to_string(id);
    return {false, model.status};
  }
  if (s.pick == PolePick::none) {
    s.selected_pole = id;
    return {};
  }
  if (s.pick_left < 0) {
    s.pick_left = id;
    model.status = "pole " + std::to_string(id) + " for the left foot; now the right foot's (the same pole: both feet on it)";
    if (s.pick == PolePick::route_goal) {
      // Show where a one-pole goal would go while the right foot's pole is chosen.
      s.goal = {id, id};
      plan_to_goal(model, s);
      if (model.status.rfind("route:", 0) != 0) {
        model.status = "pole " + std::to_string(id) + " for the left foot; now the right foot's (the same pole: both feet on it)";
      }
    }
    return {};
  }
  const int left = s.pick_left;
  const PolePick what = s.pick;
  s.pick = PolePick::none;
  s.pick_left = -1;
  if (what == PolePick::route_goal) {
    s.goal = {left, id};
    plan_to_goal(model, s);
    return {s.has_plan && s.plan.feasible, model.status};
  }
  const size_t index = static_cast<size_t>(s.item_first);
  if (index >= model.doc.routine.size()) return {false, "pick poles: the item is gone"};
  RoutineItem item = model.doc.routine[index];
  item.left_pole = left;
  item.right_pole = id;
  return set_routine_item(model, index, item);
}

void end_pole_pick(EditorModel& model, DirectState& s) {
  if (s.pick == PolePick::route_goal && s.pick_left >= 0) {
    s.goal = {s.pick_left, s.pick_left};
    s.pick = PolePick::none;
    s.pick_left = -1;
    plan_to_goal(model, s);
    return;
  }
  if (s.pick != PolePick::none) model.status = "pick cancelled";
  s.pick = PolePick::none;
  s.pick_left = -1;
}

void plan_to_goal(EditorModel& model, DirectState& s) {
  const size_t n = model.doc.routine.size();
  if (s.plan_replace && s.has_items() && static_cast<size_t>(s.item_last) < n) {
    s.plan_first = static_cast<size_t>(s.item_first);
    s.plan_end = static_cast<size_t>(s.item_last) + 1;
  } else {
    s.plan_first = s.plan_end = n;
  }
  s.plan = s.plan_first == n ? plan_route_from_end(model, s.goal, s.max_v0) : plan_route_at(model, s.plan_first, s.goal, s.max_v0);
  s.has_plan = true;
  s.plan_path.clear();
  if (!s.plan.feasible) {
    model.status = "route: " + message_of(s.plan.error);
    return;
  }
  s.plan_path = route_path(model.doc.poles, route_start_at(model, s.plan_first), s.plan.moves);
  char buf[200];
  std::snprintf(buf, sizeof buf, "route to poles %d, %d: %zu moves, %.2f s (%zu states expanded): Accept to %s", s.goal.left,
                s.goal.right, s.plan.moves.size(), s.plan.duration, s.plan.expanded,
                s.plan_first == s.plan_end ? "append it" : "replace the selected items");
  model.status = buf;
}

Result accept_plan(EditorModel& model, DirectState& s) {
  if (!s.has_plan || !s.plan.feasible) {
    model.status = "route: no plan to accept";
    return {false, model.status};
  }
  const Result r = replace_with_route(model, s.plan_first, s.plan_end, s.plan);
  if (r) {
    const int moves = static_cast<int>(s.plan.moves.size());
    s.select_item(static_cast<int>(s.plan_first), false);
    s.item_last = static_cast<int>(s.plan_first) + moves - 1;
    discard_plan(s);
  }
  return r;
}

void discard_plan(DirectState& s) {
  s.has_plan = false;
  s.plan = {};
  s.plan_path.clear();
}

void reset_directing(DirectState& s) {
  discard_plan(s);
  s.pick = PolePick::none;
  s.select_item(-1, false);
  s.selected_pole = -1;
}

}  // namespace meihua::ui
