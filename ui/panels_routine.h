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
// The File > Open... dialog (a modal), when the menu item asked for it.
void draw_open_dialog(EditorUi& ui);
void draw_routine_view_menu_items(EditorUi& ui);

// The viewport's stage mode and pole picking (ui/direct_state.h), called by
// draw_viewport right after its full-size invisible button: a left click on the floor
// adds a pole (stage mode), a left drag on a pole moves it, a click on a pole selects it
// or, while picking, names it. Returns true when the left button's gesture is taken (the
// camera does not orbit). o, size: the viewport's region (logical pixels).
bool stage_viewport_input(EditorUi& ui, ImVec2 o, ImVec2 size);
// Inside the viewport's clip rect: the selected and hovered poles, the pick's hint, the
// planned route's stance marks.
void draw_stage_overlay(EditorUi& ui, ImDrawList* dl, ImVec2 o, ImVec2 size);
// The viewport's small tool window (top right): stage mode, delete pole, the plan's
// Accept / Discard. Drawn after the viewport (on top of it).
void draw_stage_toolbar(EditorUi& ui);
// Window tests (--print-geometry): where the directing widgets and the poles are, as
// "geometry direct ..." lines in window pixels (k: the UI scale).
std::string direct_geometry(EditorUi& ui, float k);
// Remembers the last item's rectangle under `name` for direct_geometry.
void note_direct_rect(EditorUi& ui, const std::string& name);

}  // namespace meihua::ui
