// meihua editor: the routine panel (items in order: insert, delete, duplicate, reorder,
// change an action's kind, target poles, V0 and arc; infeasible changes refused with the
// reason and the nearest fix; "Plan route...") and the stage panel (poles: add, move,
// height and radius, delete). Floating windows over the fixed layout; they change the
// document only through ui/routine_commands.h.
#pragma once

#include "ui/editor_ui.h"

namespace meihua::ui {

// Both panels start hidden; View > Routine / Stage shows them.
void draw_routine_panel(EditorUi& ui);
void draw_stage_panel(EditorUi& ui);
// Menu items: File > New stage (empty, or a layout: the performer on its first poles),
// View > Routine panel / Stage panel.
void draw_new_stage_menu_items(EditorUi& ui);
void draw_routine_view_menu_items(EditorUi& ui);
bool& routine_panel_open();
bool& stage_panel_open();

}  // namespace meihua::ui
