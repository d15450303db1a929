// The status bar: saved or not, the undo label, the last message, the frame time.
#include "ui/editor_ui.h"

#include <algorithm>
#include <cstdio>
#include <string>

namespace meihua::ui {

void draw_status_bar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  place(ui.layout.status);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 3));
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                     ImGuiWindowFlags_NoBackground);
  ImGui::PopStyleVar();
  ImGui::Text("%s", m.dirty() ? "modified" : "saved");
  ImGui::SameLine(90);
  const std::string undo_text = "undo: " + (m.history.can_undo() ? std::string(m.history.undo_label()) : std::string("-"));
  text_fitted(undo_text.c_str(), 230.0f, ImGui::GetColorU32(ImGuiCol_TextDisabled));
  // The message gets the room up to the frame time on the right, shortened to fit (the
  // whole message as a tooltip), never over it.
  char right_text[64];
  std::snprintf(right_text, sizeof right_text, "%.1f ms  %zu sel", 1000.0f / std::max(ImGui::GetIO().Framerate, 1.0f),
                m.selection.keys.size());
  const float right_x = ImGui::GetWindowWidth() - ImGui::GetStyle().WindowPadding.x - ImGui::CalcTextSize("000.0 ms  00000 sel").x;
  ImGui::SameLine(330);
  const float room = right_x - ImGui::GetCursorPosX() - 12.0f;
  if (!m.status.empty()) {
    text_fitted(m.status.c_str(), room);
  } else {
    text_fitted("space play  I insert  X delete  G grab  Home frame all  arrows step  Up/Down keys  ctrl+Z undo  ctrl+S save  F1 keys", room,
                ImGui::GetColorU32(ImGuiCol_TextDisabled));
  }
  ui.status_message = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
  ImGui::SameLine(right_x);
  ImGui::TextDisabled("%s", right_text);
  ui.status_frame_time = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
  ImGui::End();
}

}  // namespace meihua::ui
