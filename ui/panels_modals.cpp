// The modal dialogs: unsaved changes, autosave recovery, save as.
#include "ui/editor_ui.h"

#include <GLFW/glfw3.h>
#include <cstdio>
#include <cstring>

namespace meihua::ui {

void draw_modals(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (ui.ask_close) {
    ImGui::OpenPopup("Unsaved changes");
    ui.ask_close = false;
  }
  if (ui.ask_recover) {
    ImGui::OpenPopup("Recover autosave");
    ui.ask_recover = false;
  }
  if (ui.ask_save_as) {
    if (ui.save_as_path[0] == 0) std::snprintf(ui.save_as_path, sizeof ui.save_as_path, "%s", m.path.empty() ? "performance.json" : m.path.c_str());
    ImGui::OpenPopup("Save as");
    ui.ask_save_as = false;
  }
  const ImVec2 centre(ImGui::GetIO().DisplaySize.x * 0.5f, ImGui::GetIO().DisplaySize.y * 0.5f);
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s has changes that are not saved.", m.path.empty() ? "The document" : m.path.c_str());
    ImGui::Text("Save them before closing?");
    ImGui::Separator();
    if (ImGui::Button("Save and close", ImVec2(130, 0))) {
      if (m.path.empty()) {
        ui.quit_after_save = true;
        ui.ask_save_as = true;
      } else if (save(m)) {
        ui.quit = true;
      }
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Close without saving", ImVec2(160, 0))) {
      close_without_saving(m);
      ui.quit = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(80, 0)) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE)) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Recover autosave", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("An autosave newer than %s exists:", m.path.c_str());
    ImGui::Text("%s", ui.recover_path.c_str());
    ImGui::Text("The last session did not close cleanly. Recover its edits?");
    ImGui::Separator();
    if (ImGui::Button("Recover", ImVec2(120, 0))) {
      recover_autosave(m);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard it", ImVec2(120, 0))) {
      discard_autosave(m);
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  ImGui::SetNextWindowPos(centre, ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (ImGui::BeginPopupModal("Save as", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("File name:");
    ImGui::SetNextItemWidth(420);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();  // type the name, Enter saves
    const bool enter = ImGui::InputText("##path", ui.save_as_path, sizeof ui.save_as_path, ImGuiInputTextFlags_EnterReturnsTrue);
    if (ImGui::Button("Save", ImVec2(100, 0)) || enter) {
      if (save(m, ui.save_as_path)) {
        if (ui.quit_after_save) ui.quit = true;
        ImGui::CloseCurrentPopup();
      }
    }
    ImGui::SameLine();
    if (ImGui::Button("Cancel", ImVec2(100, 0))) {
      ui.quit_after_save = false;
      ImGui::CloseCurrentPopup();
    }
    if (!m.status.empty()) ImGui::TextColored(ImVec4(1.0f, 0.5f, 0.4f, 1.0f), "%s", m.status.c_str());
    ImGui::EndPopup();
  }
}

}  // namespace meihua::ui
