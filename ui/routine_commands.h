// meihua editor: commands that direct the routine and edit the stage (no ImGui).
//
// Like ui/commands.h, each validates, changes model.doc through model.history (one
// undoable edit) and refreshes; a refused command changes nothing and says why.
// Routine edits regenerate from the first changed item on and keep the hand edits of
// the items they do not touch (core/choreography/routine_edits.h); model.status then lists the edits
// a change dropped. Stage edits regenerate the routine with every edit kept relative to
// its item.
//
// An item that cannot be generated (a step beyond the leg's reach, a jump its V0 cannot
// make, a pole that no longer exists) is kept in the routine: the keys are those of the
// items before it, and it and the items after it have none until it is fixed
// (first_problem says which item and how; the status names it after the change). Only a
// change that leaves not even the earlier items standing is refused.
#pragma once

#include "core/route/route.h"
#include "ui/commands.h"

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace meihua::ui {

// ---- the routine ----------------------------------------------------------------------
Result insert_routine_item(EditorModel& model, size_t at, const RoutineItem& item);
Result delete_routine_item(EditorModel& model, size_t index);
Result duplicate_routine_item(EditorModel& model, size_t index);
// Moves item `from` to position `to` (the others close up).
Result move_routine_item(EditorModel& model, size_t from, size_t to);
// Replaces item `index` (kind, name such as AS1-AS6, target poles, parameters, V0 / arc).
Result set_routine_item(EditorModel& model, size_t index, const RoutineItem& item, uint64_t merge = 0);
// Replaces the whole routine (e.g. an accepted route plan appended).
Result set_routine(EditorModel& model, std::vector<RoutineItem> routine, std::string_view label);
// The hand edits of item `index`'s keys, described: what any change of that item drops.
std::vector<std::string> hand_edits_of_item(const EditorModel& model, size_t index);
// The hand edits a change of the routine to `routine` would drop ("" when none), one per line.
std::string edits_dropped_by(const EditorModel& model, const std::vector<RoutineItem>& routine);

// Why a routine item cannot be generated, and the nearest fix (empty when it can be).
struct ItemProblem {
  int index = -1;
  std::string reason;  // the generator's message
  std::string fix;     // "raise V0 to 5.42 m/s", "move pole 9 closer", "pole 42 no longer exists"
};
// The first item of `routine` on doc's stage that does not generate, or index -1.
ItemProblem first_problem(const Performance& doc, const std::vector<RoutineItem>& routine);
// first_problem of the model's routine, without generating it again when the last
// routine or stage command left every item generated.
ItemProblem current_problem(const EditorModel& model);

// ---- the stage ------------------------------------------------------------------------
// Adds a pole at (x, z) on the floor (the next free id). Refused when its top disc would
// overlap another's. Selects nothing; returns the new id in *id (optional).
Result add_pole(EditorModel& model, glm::vec2 at, float height = 1.5f, float radius = 0.15f, int* id = nullptr);
// Moves pole `id` to (x, z); refused on overlap. A drag passes one merge id.
Result move_pole(EditorModel& model, int id, glm::vec2 at, uint64_t merge = 0);
Result set_pole_size(EditorModel& model, int id, float height, float radius, uint64_t merge = 0);
// The routine items (and "start") that stand on pole `id`, e.g. "start, routine[4] (action AS2)".
std::string pole_users(const Performance& doc, int id);
// Deletes pole `id`. Refused while the start stance or the routine uses it (the message
// names the users) unless `remove_users`: then the items naming it go too.
Result delete_pole(EditorModel& model, int id, bool remove_users = false);
// Deletes pole `id` and keeps the routine as it is: the items that stand on it can no
// longer be generated and show as such (red) until they are given other poles. Refused
// while the performer starts on it.
Result delete_pole_keep_items(EditorModel& model, int id);
// The first pole whose top disc overlaps another's, as a message, or "".
std::string overlap_problem(const std::vector<Pole>& poles);

// ---- routes -----------------------------------------------------------------------------
// Plans from where the routine ends to `to` (core/route/route.h) without changing anything.
RouteResult plan_route_from_end(const EditorModel& model, RouteStance to, double max_v0 = 5.0);
// Plans from the stance before routine item `first` (the stance the routine reaches
// there; first = the routine's length: its end). Refused (bad_request, error) when an
// item before `first` cannot be generated.
RouteResult plan_route_at(const EditorModel& model, size_t first, RouteStance to, double max_v0 = 5.0);
// The stance before item `first` (the poles under the feet), {-1, -1} when unknown.
RouteStance route_start_at(const EditorModel& model, size_t first);
// Appends the plan's moves to the routine (one undoable edit).
Result append_route(EditorModel& model, const RouteResult& plan);
// Replaces items [first, end) with the plan's moves (a plan from plan_route_at(first));
// first == end inserts them there. One undoable edit.
Result replace_with_route(EditorModel& model, size_t first, size_t end, const RouteResult& plan);

}  // namespace meihua::ui
