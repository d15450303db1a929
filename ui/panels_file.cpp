// File > New stage (empty, or a stage layout with the performer on its first poles) and
// File > Open... with its dialog.
#include "ui/panels_routine.h"

#include "core/io/performance_io.h"
#include "core/route/stage_layout.h"
#include "ui/direct_state.h"
#include "ui/routine_commands.h"

#include <GLFW/glfw3.h>

#include <cstdio>
#include <string>

namespace meihua::ui {
void draw_new_stage_menu_items(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const bool open = ImGui::BeginMenu("New stage");
  note_direct_rect(ui, "menu_new_stage");
  if (open) {
    const char* layouts[] = {"empty", "competition", "line:8", "grid:4x4", "random:30"};
    for (const char* l : layouts) {
      const bool chosen = ImGui::MenuItem(l);
      note_direct_rect(ui, std::string("menu_new_") + l);
      if (!chosen) continue;
      if (m.dirty()) {
        m.status = "new stage: save or undo the edits first";
        continue;
      }
      Performance p;
      if (std::string(l) == "empty") {
        p.name = "new stage";
      } else {
        StageLayoutSpec spec;
        if (parse_stage_layout(l, &spec)) continue;
        p = make_new_performance(make_stage_layout(spec), std::string("new stage: ") + l);
      }
      m.reset(std::move(p), "");
      DirectState& s = ui.panels.direct;
      reset_directing(s);
      ui.panels.routine_open = ui.panels.stage_open = true;
      if (std::string(l) == "empty") {
        // An empty floor: look down on it from the front, so a click puts a pole where it shows.
        ui.camera = render::OrbitCamera{};
        ui.camera.target = {0.0f, 0.3f, 0.0f};
        ui.camera.yaw = 0.0f;
        ui.camera.pitch = 0.6f;
        ui.camera.distance = 9.5f;
        ui.camera_framed = true;
        s.stage_mode = true;
        m.status = "new stage: click the floor to add poles (stage mode); File > Save as... to keep it";
      } else {
        ui.camera_framed = false;
        m.status = std::string("new stage (") + l + "): File > Save as... to keep it";
      }
    }
    ImGui::EndMenu();
  }
  if (ImGui::MenuItem("Open...")) {
    if (m.dirty()) {
      m.status = "open: save or undo the edits first";
    } else {
      ui.panels.open_dialog.ask = true;
    }
  }
  note_direct_rect(ui, "menu_open");
}

void draw_open_dialog(EditorUi& ui) {
  EditorModel& m = *ui.model;
  OpenDialogState& d = ui.panels.open_dialog;
  if (d.ask) {
    std::snprintf(d.path, sizeof d.path, "%s", m.path.c_str());
    d.error.clear();
    ImGui::OpenPopup("Open");
    d.ask = false;
  }
  const ImVec2 centre(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal("Open", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("Performance file:");
  ImGui::SetNextItemWidth(420);
  if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
  const bool enter = ImGui::InputText("##open_path", d.path, sizeof d.path, ImGuiInputTextFlags_EnterReturnsTrue);
  note_direct_rect(ui, "open_path");
  if (ImGui::Button("Open", ImVec2(100, 0)) || enter) {
    PerformanceLoadResult r = load_performance(d.path);
    if (r.ok()) {
      m.reset(std::move(*r.performance), d.path);
      DirectState& s = ui.panels.direct;
      reset_directing(s);
      ui.camera_framed = false;
      m.status = "opened " + std::string(d.path);
      ImGui::CloseCurrentPopup();
    } else {
      d.error = r.errors.empty() ? std::string("cannot open ") + d.path : r.errors.front().message;
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
  if (!d.error.empty()) ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "%s", d.error.c_str());
  ImGui::EndPopup();
}

}  // namespace meihua::ui
