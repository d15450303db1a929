// meihua editor: the state of directing a routine in the window (no ImGui): the stage
// mode of the viewport, the selected pole and routine items, picking poles by clicking
// them (an item's target poles, a planned route's goal) and the route plan on show.
// Editor state, like the selection: not saved, not undone; the document changes only
// through ui/routine_commands.h.
#pragma once

#include "ui/routine_commands.h"
#include "ui/stage_pick.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace meihua::ui {

enum class PolePick {
  none,
  item_poles,  // the selected item's target poles: the left foot's, then the right foot's
  route_goal,  // a route's goal stance: the left foot's pole, then the right foot's
};

struct DirectState {
  bool stage_mode = false;  // viewport: click the floor to add a pole, drag a pole to move it
  int selected_pole = -1;   // pole id, -1 none
  int item_first = -1;      // selected routine items [item_first, item_last], -1 none
  int item_last = -1;

  PolePick pick = PolePick::none;
  int pick_left = -1;       // the first pole clicked in the current pick, -1 none yet

  // "Plan route...": from the stance before `plan_first` (the routine's end when
  // appending) to `goal`.
  float max_v0 = 5.0f;
  bool plan_replace = false;  // the plan replaces the selected items (else it is appended)
  RouteStance goal;
  bool has_plan = false;
  size_t plan_first = 0, plan_end = 0;  // the items the plan replaces ([end, end) appends)
  RouteResult plan;
  std::vector<glm::vec3> plan_path;     // over the pole tops (world), drawn in the viewport

  // The pole a delete is waiting on (its users were shown; the user answers), -1 none.
  int confirm_delete = -1;

  bool has_items() const { return item_first >= 0 && item_last >= item_first; }
  void select_item(int index, bool extend);
  // Drops selections that no longer exist in `doc` (after undo, delete).
  void prune(const Performance& doc);
};

// Starts picking the selected item's target poles (refused without one, or for a
// gesture, which stands where it is) or a route's goal.
Result start_pole_pick(EditorModel& model, DirectState& s, PolePick what);
// A click on pole `id` while picking: the first click names the left foot's pole, the
// second the right foot's (the same pole again: both feet on it), which ends the pick and
// sets the item's poles (one undoable edit) or plans the route. The status says what to
// click next.
Result pick_pole_click(EditorModel& model, DirectState& s, int id);
// Esc: ends the pick. A route goal with only its left pole clicked plans to that pole
// for both feet.
void end_pole_pick(EditorModel& model, DirectState& s);

// Plans from the stance before the items the plan replaces (or the routine's end) to
// s.goal; fills s.plan, s.plan_path. The status says why when there is no route.
void plan_to_goal(EditorModel& model, DirectState& s);
// Accepts the plan on show (appends it, or replaces the items it was planned for); one
// undoable edit.
Result accept_plan(EditorModel& model, DirectState& s);
void discard_plan(DirectState& s);
// After another document is loaded or made: no plan, no pick, nothing selected.
void reset_directing(DirectState& s);

}  // namespace meihua::ui
