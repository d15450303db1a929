#include "ui/panels_routine.h"

#include "ui/routine_commands.h"

#include <cstdio>

namespace meihua::ui {
namespace {

struct StagePanel {
  int selected = -1;  // pole id
  float add_at[2] = {0.0f, 0.0f};
  float add_height = 1.5f;
  bool confirm_delete = false;
  uint64_t merge = 0;
};
StagePanel& panel() {
  static StagePanel p;
  return p;
}

}  // namespace

void draw_stage_panel(EditorUi& ui) {
  if (!stage_panel_open()) return;
  EditorModel& m = *ui.model;
  StagePanel& p = panel();
  ImGui::SetNextWindowPos(ImVec2(ui.layout.curves.x + 40, ui.layout.curves.y + 200), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(360, 300), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Stage", &stage_panel_open())) {
    ImGui::End();
    return;
  }
  ImGui::BeginChild("poles", ImVec2(0, 110), true);
  for (const Pole& pole : m.doc.poles) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "pole %3d  (%5.2f, %5.2f)  h %.2f  r %.2f", pole.id, pole.ground.x, pole.ground.y,
                  pole.height, pole.radius);
    if (ImGui::Selectable(buf, p.selected == pole.id)) {
      p.selected = pole.id;
      p.confirm_delete = false;
    }
  }
  ImGui::EndChild();
  ImGui::InputFloat2("x, z", p.add_at, "%.2f");
  ImGui::DragFloat("height", &p.add_height, 0.01f, 0.3f, 5.0f, "%.2f m");
  if (ImGui::Button("Add pole")) {
    int id = -1;
    if (add_pole(m, {p.add_at[0], p.add_at[1]}, p.add_height, 0.15f, &id)) p.selected = id;
  }
  const Pole* sel = m.doc.find_pole(p.selected);
  if (sel) {
    ImGui::Separator();
    ImGui::Text("pole %d", sel->id);
    float at[2] = {sel->ground.x, sel->ground.y};
    if (ImGui::DragFloat2("place", at, 0.01f, -100.0f, 100.0f, "%.2f")) move_pole(m, sel->id, {at[0], at[1]}, p.merge);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    sel = m.doc.find_pole(p.selected);
    if (!sel) {
      ImGui::End();
      return;
    }
    float hr[2] = {sel->height, sel->radius};
    if (ImGui::DragFloat2("height, radius", hr, 0.005f, 0.05f, 5.0f, "%.2f")) {
      set_pole_size(m, sel->id, hr[0], hr[1], p.merge);
    }
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    sel = m.doc.find_pole(p.selected);
    if (sel && ImGui::Button("Delete pole")) {
      const std::string users = pole_users(m.doc, sel->id);
      if (users.empty()) {
        delete_pole(m, sel->id);
      } else {
        p.confirm_delete = true;
        m.status = "pole " + std::to_string(sel->id) + " is used by " + users;
      }
    }
    if (sel && p.confirm_delete) {
      ImGui::TextWrapped("Used by %s.", pole_users(m.doc, sel->id).c_str());
      if (ImGui::Button("Delete it and those items")) {
        delete_pole(m, sel->id, true);
        p.confirm_delete = false;
      }
      ImGui::SameLine();
      if (ImGui::Button("Keep it")) p.confirm_delete = false;
    }
  }
  ImGui::End();
}

}  // namespace meihua::ui
