#include "ui/panels_routine.h"

#include "ui/direct_state.h"
#include "ui/routine_commands.h"

#include <algorithm>
#include <cstdio>

namespace meihua::ui {

void draw_stage_panel(EditorUi& ui) {
  draw_stage_toolbar(ui);
  if (!ui.panels.stage_open) return;
  EditorModel& m = *ui.model;
  StagePanelState& p = ui.panels.stage;
  DirectState& s = ui.panels.direct;
  s.prune(m.doc);
  // Under the Routine panel, over the right end of the timeline.
  const Rect& c = ui.layout.curves;
  const Rect& t = ui.layout.timeline;
  ImGui::SetNextWindowPos(ImVec2(c.x + 4, t.y + 4), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(std::max(300.0f, c.w - 8), std::max(200.0f, t.h - 8)), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Stage", &ui.panels.stage_open)) {
    ImGui::End();
    return;
  }
  ImGui::Checkbox("Stage mode in the viewport", &s.stage_mode);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Click the floor to add a pole, drag a pole to move it, Delete deletes the selected one");
  ImGui::BeginChild("poles", ImVec2(0, 110), true);
  for (const Pole& pole : m.doc.poles) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "pole %3d  (%5.2f, %5.2f)  h %.2f  r %.2f", pole.id, pole.ground.x, pole.ground.y,
                  pole.height, pole.radius);
    if (ImGui::Selectable(buf, s.selected_pole == pole.id)) {
      s.selected_pole = pole.id;
      s.confirm_delete = -1;
    }
  }
  ImGui::EndChild();
  ImGui::InputFloat2("x, z", p.add_at, "%.2f");
  ImGui::DragFloat("height", &p.add_height, 0.01f, 0.3f, 5.0f, "%.2f m");
  if (ImGui::Button("Add pole")) {
    int id = -1;
    if (add_pole(m, {p.add_at[0], p.add_at[1]}, p.add_height, 0.15f, &id)) s.selected_pole = id;
  }
  const Pole* sel = m.doc.find_pole(s.selected_pole);
  if (sel) {
    ImGui::Separator();
    ImGui::Text("pole %d", sel->id);
    float at[2] = {sel->ground.x, sel->ground.y};
    if (ImGui::DragFloat2("place", at, 0.01f, -100.0f, 100.0f, "%.2f")) move_pole(m, sel->id, {at[0], at[1]}, p.merge);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    sel = m.doc.find_pole(s.selected_pole);
    if (!sel) {
      ImGui::End();
      return;
    }
    float hr[2] = {sel->height, sel->radius};
    if (ImGui::DragFloat2("height, radius", hr, 0.005f, 0.05f, 5.0f, "%.2f")) {
      set_pole_size(m, sel->id, hr[0], hr[1], p.merge);
    }
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    sel = m.doc.find_pole(s.selected_pole);
    if (sel && ImGui::Button("Delete pole")) {
      const std::string users = pole_users(m.doc, sel->id);
      if (users.empty()) {
        delete_pole(m, sel->id);
      } else {
        s.confirm_delete = sel->id;
        m.status = "pole " + std::to_string(sel->id) + " is used by " + users;
      }
    }
    sel = m.doc.find_pole(s.selected_pole);
    if (sel && s.confirm_delete == sel->id) {
      const std::string users = pole_users(m.doc, sel->id);
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 170, 90, 255));
      ImGui::TextWrapped("Pole %d is used by %s. Delete it?", sel->id, users.c_str());
      ImGui::PopStyleColor();
      if (users.rfind("start", 0) == 0) {
        ImGui::TextWrapped("The performer starts on it: it cannot go.");
      } else {
        if (ImGui::Button("Delete it and those items")) {
          delete_pole(m, sel->id, true);
          s.confirm_delete = -1;
        }
        ImGui::SameLine();
        if (ImGui::Button("Delete it, keep the items")) {
          // They turn red (a pole that no longer exists) until given other poles.
          delete_pole_keep_items(m, sel->id);
          s.confirm_delete = -1;
        }
        if (ImGui::IsItemHovered()) ImGui::SetTooltip("The items that stand on it show in red in the Routine panel until you pick other poles");
        ImGui::SameLine();
      }
      if (ImGui::Button("Keep it")) s.confirm_delete = -1;
    }
  }
  ImGui::End();
}

}  // namespace meihua::ui
