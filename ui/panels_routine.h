// meihua editor: the routine panel (items in order: insert, delete, duplicate, reorder,
// change an action's kind, target poles, V0 and arc; infeasible changes refused with the
// reason and the nearest fix; "Plan route...") and the stage panel (poles: add, move,
// height and radius, delete). Floating windows over the fixed layout; they change the
// document only through ui/routine_commands.h.
#pragma once

#include "ui/editor_ui.h"

namespace meihua::ui {

void draw_routine_panel(EditorUi& ui);
void draw_stage_panel(EditorUi& ui);

}  // namespace meihua::ui
