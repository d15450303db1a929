// The layout, menu bar, viewport overlays and camera input, jump panel, status bar,
// modals and keyboard shortcuts.
#include "ui/editor_ui.h"

#include "ui/panels_routine.h"
#include "ui/scene_frame.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace meihua::ui {
namespace {

constexpr float kRadToDeg = 57.29577951308232f;

void place(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
}

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground;

bool key_pressed(int glfw_key, bool repeat = false) { return ImGui::IsKeyPressed(glfw_key, repeat); }

void cancel_grab(EditorUi& ui) {
  if (!ui.grab) return;
  end_drag(*ui.model);
  if (ui.model->history.revision() != ui.grab_revision) undo(*ui.model);
  ui.grab = false;
}

}  // namespace

bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra) {
  place(rect);
  if (ImGui::Begin(name, nullptr, kPanelFlags | extra)) return true;
  ImGui::End();
  return false;
}

Layout compute_layout(float width, float height) {
  Layout l;
  const float menu_h = 20.0f, status_h = 22.0f;
  const float timeline_h = std::min(278.0f, std::max(140.0f, height * 0.45f));
  const float top_h = std::max(height - menu_h - status_h - timeline_h, 60.0f);
  const float right_w = std::min(std::max(500.0f, width * 0.42f), width * 0.6f);
  const float view_w = std::max(width - right_w, 60.0f);
  l.menu = {0, 0, width, menu_h};
  l.viewport = {0, menu_h, view_w, top_h};
  const float jump_h = std::min(158.0f, top_h * 0.45f);
  l.curves = {view_w, menu_h, width - view_w, top_h - jump_h};
  l.jump = {view_w, menu_h + top_h - jump_h, width - view_w, jump_h};
  l.timeline = {0, menu_h + top_h, width, timeline_h};
  l.status = {0, height - status_h, width, status_h};
  return l;
}

void request_save(EditorUi& ui) {
  if (ui.model->path.empty()) {
    ui.ask_save_as = true;
    return;
  }
  save(*ui.model);
}

void draw_menu_bar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    draw_new_stage_menu_items(ui);
    if (ImGui::MenuItem("Save", "Ctrl+S")) request_save(ui);
    if (ImGui::MenuItem("Save as...")) ui.ask_save_as = true;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Ctrl+Q")) {
      if (m.dirty()) ui.ask_close = true;
      else ui.quit = true;
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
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
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame all", "Home")) frame_all(ui);
    if (ImGui::MenuItem("Frame stage")) ui.camera_framed = false;
    ImGui::MenuItem("Loop playback", nullptr, &m.view.loop);
    draw_routine_view_menu_items(ui);
    ImGui::EndMenu();
  }
  ImGui::TextDisabled("   %s%s   %s", m.path.empty() ? "(demo, not saved)" : m.path.c_str(), m.dirty() ? " *" : "",
                      m.doc.name.c_str());
  ImGui::EndMainMenuBar();
}

void draw_viewport(EditorUi& ui) {
  EditorModel& m = *ui.model;
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  const bool open = begin_panel("Viewport", ui.layout.viewport, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  ImGui::PopStyleVar();
  if (!open) {
    return;
  }
  const ImVec2 o = ImGui::GetCursorScreenPos();
  const ImVec2 size = ImGui::GetContentRegionAvail();
  const ImVec2 scale = ImGui::GetIO().DisplayFramebufferScale;
  ui.viewport_pixels = {o.x * scale.x, o.y * scale.y, std::max(size.x, 1.0f) * scale.x, std::max(size.y, 1.0f) * scale.y};
  const float aspect = size.y > 0 ? size.x / size.y : 1.0f;
  if (!ui.camera_framed) {
    std::vector<render::ScenePole> poles;
    for (const Pole& p : m.doc.poles) poles.push_back({p.id, p.ground.x, p.ground.y, p.height, p.radius});
    ui.camera = render::frame_stage(poles, aspect);
    ui.camera_framed = true;
  }

  // Camera: left drag orbits, right/middle drag pans, wheel zooms; numpad 4/6/8/2 and +/-.
  ImGui::InvisibleButton("##view", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const ImGuiIO& io = ImGui::GetIO();
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ui.grab) ui.camera.orbit(-io.MouseDelta.x * 0.008f, io.MouseDelta.y * 0.008f);
    if (ImGui::IsMouseDown(ImGuiMouseButton_Right) || ImGui::IsMouseDown(ImGuiMouseButton_Middle)) {
      ui.camera.pan(-io.MouseDelta.x / std::max(size.y, 1.0f), io.MouseDelta.y / std::max(size.y, 1.0f));
    }
  }
  if (ImGui::IsItemHovered()) {
    if (io.MouseWheel != 0.0f) ui.camera.zoom(std::pow(0.88f, io.MouseWheel));
    if (!io.WantTextInput) {
      if (key_pressed(GLFW_KEY_KP_4, true)) ui.camera.orbit(-0.12f, 0.0f);
      if (key_pressed(GLFW_KEY_KP_6, true)) ui.camera.orbit(0.12f, 0.0f);
      if (key_pressed(GLFW_KEY_KP_8, true)) ui.camera.orbit(0.0f, 0.08f);
      if (key_pressed(GLFW_KEY_KP_2, true)) ui.camera.orbit(0.0f, -0.08f);
      if (key_pressed(GLFW_KEY_KP_ADD, true) || key_pressed(GLFW_KEY_EQUAL, true)) ui.camera.zoom(0.9f);
      if (key_pressed(GLFW_KEY_KP_SUBTRACT, true) || key_pressed(GLFW_KEY_MINUS, true)) ui.camera.zoom(1.1f);
      if (key_pressed(GLFW_KEY_KP_DECIMAL) || key_pressed(GLFW_KEY_F)) ui.camera_framed = false;
    }
  }

  // Overlays: pole labels, the highlighted effector, the playhead's time.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const glm::mat4 view_proj = ui.camera.projection(aspect) * ui.camera.view();
  auto project = [&](const glm::vec3& p, ImVec2& out) {
    const glm::vec4 c = view_proj * glm::vec4(p, 1.0f);
    if (c.w <= 1e-4f) return false;
    out = ImVec2(o.x + (c.x / c.w * 0.5f + 0.5f) * size.x, o.y + (c.y / c.w * 0.5f + 0.5f) * size.y);
    return out.x >= o.x && out.y >= o.y && out.x < o.x + size.x && out.y < o.y + size.y;
  };
  ImGui::PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
  for (const Pole& p : m.doc.poles) {
    ImVec2 s;
    if (!project(p.top() + glm::vec3(0.0f, 0.05f, 0.0f), s)) continue;
    char label[16];
    std::snprintf(label, sizeof label, "%d", p.id);
    const ImVec2 ts = ImGui::CalcTextSize(label);
    dl->AddRectFilled(ImVec2(s.x - ts.x * 0.5f - 3, s.y - ts.y - 4), ImVec2(s.x + ts.x * 0.5f + 3, s.y - 2), IM_COL32(20, 20, 24, 170), 3.0f);
    dl->AddText(ImVec2(s.x - ts.x * 0.5f, s.y - ts.y - 3), IM_COL32(255, 240, 200, 255), label);
  }
  if (m.selection.active) {
    ImVec2 s;
    if (auto p = key_effector(m, *m.selection.active, &ui.pose); p && project(*p, s)) {
      dl->AddCircle(s, 9.0f, IM_COL32(255, 230, 60, 255), 20, 2.0f);
      const Key& k = m.doc.timeline.track(m.selection.active->track).keys[static_cast<size_t>(m.selection.active->index)];
      char label[64];
      std::snprintf(label, sizeof label, "%s %s @ %.2fs", std::string(track_name(m.selection.active->track)).c_str(),
                    std::string(poser_name(k.poser)).c_str(), k.time);
      dl->AddText(ImVec2(s.x + 12, s.y - 7), IM_COL32(255, 230, 60, 255), label);
    }
  }
  char info[96];
  std::snprintf(info, sizeof info, "frame %d   %.3f s%s", m.view.frame(), m.view.playhead, m.view.playing ? "   playing" : "");
  dl->AddText(ImVec2(o.x + 8, o.y + 6), IM_COL32(255, 255, 255, 230), info);
  dl->AddText(ImVec2(o.x + 8, o.y + size.y - 20), IM_COL32(220, 220, 230, 160),
              "drag: orbit   right drag: pan   wheel: zoom   F: frame stage");
  ImGui::PopClipRect();
  ImGui::End();
}

void draw_jump_panel(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!begin_panel("Jump", ui.layout.jump, ImGuiWindowFlags_NoScrollbar)) return;
  const auto& jumps = m.doc.timeline.jumps;
  if (jumps.empty()) {
    ImGui::TextDisabled("This performance has no jumps.");
    ImGui::End();
    return;
  }
  if (m.selection.jump < 0 || static_cast<size_t>(m.selection.jump) >= jumps.size()) m.selection.jump = 0;
  const int j = m.selection.jump;
  const JumpSpan& span = jumps[static_cast<size_t>(j)];
  char label[96];
  std::snprintf(label, sizeof label, "jump %d: pole %d -> %d  (%.2f s)", j, span.from_pole, span.to_pole, span.takeoff);
  ImGui::PushItemWidth(230);
  if (ImGui::BeginCombo("##jump", label)) {
    for (size_t i = 0; i < jumps.size(); ++i) {
      std::snprintf(label, sizeof label, "jump %zu: pole %d -> %d  (%.2f s)", i, jumps[i].from_pole, jumps[i].to_pole, jumps[i].takeoff);
      if (ImGui::Selectable(label, static_cast<int>(i) == j)) m.selection.jump = static_cast<int>(i);
    }
    ImGui::EndCombo();
  }
  ImGui::PopItemWidth();
  ImGui::SameLine();
  if (ImGui::SmallButton("Go to")) m.view.scrub_to(span.anticipate_start, m.duration(), true);
  const JumpStatus st = static_cast<size_t>(j) < m.jumps.size() ? m.jumps[static_cast<size_t>(j)] : JumpStatus{};
  const int item = span.routine_index;
  if (item >= 0 && static_cast<size_t>(item) < m.doc.routine.size()) {
    JumpParams p = m.doc.routine[static_cast<size_t>(item)].jump;
    ImGui::PushItemWidth(200);
    float v0 = p.v0;
    const bool v_changed = ImGui::SliderFloat("V0 m/s", &v0, 0.5f, 12.0f, "%.2f");
    if (ImGui::IsItemActivated()) ui.jump_merge = next_merge_id();
    if (v_changed && v0 > 0.0f) set_jump(m, j, {v0, p.high_arc}, ui.jump_merge);
    ImGui::SameLine();
    int arc = p.high_arc ? 1 : 0;
    bool arc_changed = ImGui::RadioButton("low arc", &arc, 0);
    ImGui::SameLine();
    arc_changed |= ImGui::RadioButton("high arc", &arc, 1);
    if (arc_changed) set_jump(m, j, {p.v0, arc == 1});
    float g = static_cast<float>(m.doc.g);
    const bool g_changed = ImGui::DragFloat("g m/s2", &g, 0.02f, 0.5f, 30.0f, "%.2f");
    if (ImGui::IsItemActivated()) ui.jump_merge = next_merge_id();
    if (g_changed && g > 0.0f) set_gravity(m, g, ui.jump_merge);
    ImGui::PopItemWidth();
  }
  if (st.reachable) {
    ImGui::Text("R %.3f m   dh %+.3f m   theta %.1f deg   H %.3f m   T %.3f s", st.distance, st.rise, st.theta * kRadToDeg,
                st.apex, st.flight_time);
    ImGui::TextDisabled("takeoff %.3f s  landing %.3f s   least V0 %.2f m/s", span.takeoff, span.landing, st.least_v0);
  } else {
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "UNREACHABLE: %s", st.problem.c_str());
    if (st.least_v0 > 0.0) {
      std::snprintf(label, sizeof label, "Use least V0 + 2%% (%.2f m/s)", st.least_v0 * 1.02);
      if (ImGui::Button(label) && item >= 0) {
        set_jump(m, j, {static_cast<float>(st.least_v0 * 1.02), m.doc.routine[static_cast<size_t>(item)].jump.high_arc});
      }
    }
  }
  ImGui::End();
}

void draw_status_bar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  place(ui.layout.status);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(8, 3));
  ImGui::Begin("##status", nullptr, ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                     ImGuiWindowFlags_NoBackground);
  ImGui::PopStyleVar();
  ImGui::Text("%s", m.dirty() ? "modified" : "saved");
  ImGui::SameLine(90);
  ImGui::TextDisabled("undo: %s", m.history.can_undo() ? std::string(m.history.undo_label()).c_str() : "-");
  ImGui::SameLine(330);
  if (!m.status.empty()) ImGui::Text("%s", m.status.c_str());
  else ImGui::TextDisabled("space play  I insert  X delete  G grab  Home frame all  arrows step  ctrl+Z undo  ctrl+S save");
  ImGui::SameLine(ImGui::GetWindowWidth() - 150);
  ImGui::TextDisabled("%.1f ms  %zu sel", 1000.0f / std::max(ImGui::GetIO().Framerate, 1.0f), m.selection.keys.size());
  ImGui::End();
}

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
    ImGui::Text("%s has changes that are not saved.", m.path.empty() ? "The demo" : m.path.c_str());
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

void handle_shortcuts(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const ImGuiIO& io = ImGui::GetIO();
  const double duration = m.duration();
  // G grab runs over frames: the keys follow the mouse until a click or Enter confirms
  // it, Esc or a right click cancels it.
  if (ui.grab) {
    drag_keys(m, ui.key_drag, (io.MousePos.x - ui.grab_mouse_x) / m.view.pixels_per_second, io.KeyCtrl);
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) || key_pressed(GLFW_KEY_ENTER) || key_pressed(GLFW_KEY_KP_ENTER)) {
      end_drag(m);
      ui.grab = false;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || key_pressed(GLFW_KEY_ESCAPE)) {
      cancel_grab(ui);
    }
    return;
  }
  if (io.WantTextInput || ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId)) return;
  const bool ctrl = io.KeyCtrl, shift = io.KeyShift;
  if (ctrl) {
    if (key_pressed(GLFW_KEY_Z, true)) shift ? redo(m) : undo(m);
    if (key_pressed(GLFW_KEY_Y, true)) redo(m);
    if (key_pressed(GLFW_KEY_S)) request_save(ui);
    if (key_pressed(GLFW_KEY_Q)) {
      if (m.dirty()) ui.ask_close = true;
      else ui.quit = true;
    }
    if (key_pressed(GLFW_KEY_C)) copy_selected(m);
    if (key_pressed(GLFW_KEY_V)) paste(m, m.view.playhead);
    return;
  }
  if (key_pressed(GLFW_KEY_SPACE)) m.view.toggle_play(duration);
  if (key_pressed(GLFW_KEY_I)) insert_key(m, m.selection.track, m.view.playhead);
  if (key_pressed(GLFW_KEY_X) || key_pressed(GLFW_KEY_DELETE)) delete_selected(m);
  if (key_pressed(GLFW_KEY_HOME)) frame_all(ui);
  if (key_pressed(GLFW_KEY_LEFT, true)) m.view.step_frames(-1, duration);
  if (key_pressed(GLFW_KEY_RIGHT, true)) m.view.step_frames(1, duration);
  if (key_pressed(GLFW_KEY_A)) {
    if (io.KeyAlt) m.selection.clear();
    else m.selection.select_all(m.doc);
  }
  if (key_pressed(GLFW_KEY_G) && ui.gesture == TimelineGesture::none) {
    ui.grab_revision = m.history.revision();
    if (begin_key_drag(m, ui.key_drag, m.ripple)) {
      ui.grab = true;
      ui.grab_mouse_x = io.MousePos.x;
      m.status = "grab: move the mouse, click or Enter to confirm, Esc to cancel (ctrl: no snapping)";
    }
  }
}

}  // namespace meihua::ui
