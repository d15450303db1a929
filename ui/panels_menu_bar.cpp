// The menu bar: File, Edit, View, Playback, Help.
#include "ui/editor_ui.h"
#include "ui/export_menu.h"
#include "ui/panels_routine.h"

#include <cstdio>
#include <string>

namespace meihua::ui {

void request_save(EditorUi& ui) {
  if (ui.model->path.empty()) {
    ui.ask_save_as = true;
    return;
  }
  save(*ui.model);
}

// ImGui::BeginMenu, except for one thing: with a menu open, moving to another title
// opens that one (hover), and ImGui 1.86 then takes the click that follows as "click an
// open menu again to close it", so a click on another menu closed everything. A menu that
// hover opened stays open on that first click.
bool menu(EditorUi& ui, const char* name, const std::string& previous) {
  const bool open = ImGui::BeginMenu(name);
  ui.menu_labels.push_back({name, item_rect()});
  const bool clicked = ImGui::IsMouseClicked(ImGuiMouseButton_Left) && ImGui::IsMouseHoveringRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax());
  if (open && previous != name) ui.menu_hover_opened = clicked ? std::string() : std::string(name);
  if (!open && clicked && previous == name) {
    if (ui.menu_hover_opened == name) ImGui::OpenPopup(name);
    ui.menu_hover_opened.clear();
  }
  return open;
}

void draw_menu_bar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const std::string previous = ui.open_menu;
  ui.open_menu.clear();
  ui.menu_labels.clear();
  if (!ImGui::BeginMainMenuBar()) return;
  const bool open_File = menu(ui, "File", previous);
  if (open_File) {
    ui.open_menu = "File";
    draw_new_stage_menu_items(ui);
    if (ImGui::MenuItem("Save", "Ctrl+S")) request_save(ui);
    if (ImGui::MenuItem("Save as...")) ui.ask_save_as = true;
    if (ImGui::BeginMenu("Export")) {
      if (ImGui::MenuItem("glTF (.glb)")) export_document(m, ExportKind::gltf);
      if (ImGui::MenuItem("BVH (.bvh)")) export_document(m, ExportKind::bvh);
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
      if (m.dirty()) ui.ask_close = true;
      else ui.quit = true;
    }
    ImGui::EndMenu();
  }
  const bool open_Edit = menu(ui, "Edit", previous);
  if (open_Edit) {
    ui.open_menu = "Edit";
    std::string u = "Undo " + std::string(m.history.undo_label());
    std::string r = "Redo " + std::string(m.history.redo_label());
    if (ImGui::MenuItem(u.c_str(), "Ctrl+Z", false, m.history.can_undo())) undo(m);
    if (ImGui::MenuItem(r.c_str(), "Ctrl+Shift+Z", false, m.history.can_redo())) redo(m);
    ImGui::Separator();
    if (ImGui::MenuItem("Insert key", "I")) insert_key(m, m.selection.track, m.view.playhead);
    if (ImGui::MenuItem("Delete keys", "X")) delete_selected(m);
    if (ImGui::MenuItem("Copy keys", "Ctrl+C")) copy_selected(m);
    if (ImGui::MenuItem("Paste keys", "Ctrl+V", false, !m.clipboard.empty())) paste(m, m.view.playhead);
    if (ImGui::MenuItem("Select all", "A")) m.selection.select_all(m.doc);
    ImGui::MenuItem("Ripple retime", nullptr, &m.ripple);
    ImGui::Separator();
    if (ImGui::MenuItem("Regenerate keys from routine")) regenerate(m);
    ImGui::EndMenu();
  }
  const bool open_View = menu(ui, "View", previous);
  if (open_View) {
    ui.open_menu = "View";
    if (ImGui::MenuItem("Frame all", "Home")) frame_all(ui);
    if (ImGui::MenuItem("Frame stage", "F")) ui.camera_framed = false, ui.follow = false;
    if (ImGui::MenuItem("Frame performer", "Shift+F")) ui.frame_performer_request = true;
    ImGui::MenuItem("Camera follows performer", "C", &ui.follow);
    ImGui::Separator();
    ImGui::MenuItem("Onion skin", "O", &ui.onion_skin);
    ImGui::MenuItem("Motion trails", "Shift+T", &ui.motion_trails);
    draw_routine_view_menu_items(ui);
    ImGui::EndMenu();
  }
  const bool open_Playback = menu(ui, "Playback", previous);
  if (open_Playback) {
    ui.open_menu = "Playback";
    if (ImGui::MenuItem(m.view.playing ? "Pause" : "Play", "Space")) m.view.toggle_play(m.duration());
    ImGui::MenuItem("Loop", nullptr, &m.view.loop);
    ImGui::Separator();
    if (ImGui::MenuItem("Set in point", "[")) m.view.set_in(m.view.playhead, m.duration());
    if (ImGui::MenuItem("Set out point", "]")) m.view.set_out(m.view.playhead, m.duration());
    if (ImGui::MenuItem("Clear preview range", "\\", false, m.view.has_range())) m.view.clear_range();
    ImGui::Separator();
    for (double s : {0.25, 0.5, 0.75, 1.0, 1.5, 2.0}) {
      char label[24];
      std::snprintf(label, sizeof label, "Speed %gx", s);
      if (ImGui::MenuItem(label, nullptr, m.view.speed == s)) m.view.set_speed(s);
    }
    ImGui::EndMenu();
  }
  const bool open_Help = menu(ui, "Help", previous);
  if (open_Help) {
    ui.open_menu = "Help";
    if (ImGui::MenuItem("Keys", "F1")) ui.show_keys = true;
    ImGui::EndMenu();
  }
  ImGui::TextDisabled("   %s%s   %s", m.path.empty() ? "(no file yet)" : m.path.c_str(), m.dirty() ? " *" : "",
                      m.doc.name.c_str());
  ImGui::EndMainMenuBar();
}

}  // namespace meihua::ui
