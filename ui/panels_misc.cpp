// The layout, menu bar, viewport overlays and camera input, jump panel, status bar,
// modals and keyboard shortcuts.
#include "ui/editor_ui.h"

#include "ui/export_menu.h"
#include "ui/onion.h"
#include "ui/panels_routine.h"
#include "ui/scene_frame.h"

#include <imgui_internal.h>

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

Rect item_rect() {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  return {a.x, a.y, b.x - a.x, b.y - a.y};
}

bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra) {
  place(rect);
  if (ImGui::Begin(name, nullptr, kPanelFlags | extra)) return true;
  ImGui::End();
  return false;
}

void same_line_if_fits(float width) {
  const float right = ImGui::GetWindowContentRegionMax().x + ImGui::GetWindowPos().x;
  ImGui::SameLine();
  if (ImGui::GetCursorScreenPos().x + width > right) ImGui::NewLine();
}

bool text_fitted(const char* text, float width, ImU32 color) {
  const float full = ImGui::CalcTextSize(text).x;
  if (color) ImGui::PushStyleColor(ImGuiCol_Text, color);
  bool shortened = false;
  if (full <= width) {
    ImGui::TextUnformatted(text);
  } else {
    // The longest prefix that fits with "..." (binary search over the length).
    const size_t n = std::strlen(text);
    const float dots = ImGui::CalcTextSize("...").x;
    size_t lo = 0, hi = n;
    while (lo < hi) {
      const size_t mid = (lo + hi + 1) / 2;
      if (ImGui::CalcTextSize(text, text + mid).x + dots <= width) lo = mid;
      else hi = mid - 1;
    }
    std::string cut(text, lo);
    cut += "...";
    ImGui::TextUnformatted(cut.c_str());
    shortened = true;
  }
  if (color) ImGui::PopStyleColor();
  if (shortened && ImGui::IsItemHovered()) {
    ImGui::BeginTooltip();
    ImGui::PushTextWrapPos(ImGui::GetFontSize() * 35.0f);
    ImGui::TextUnformatted(text);
    ImGui::PopTextWrapPos();
    ImGui::EndTooltip();
  }
  return shortened;
}

Layout compute_layout(float width, float height) {
  Layout l;
  width = std::max(width, 0.0f);
  height = std::max(height, 0.0f);
  const float menu_h = std::min(20.0f, height), status_h = std::min(22.0f, height - menu_h);
  const float middle = std::max(height - menu_h - status_h, 0.0f);
  // The timeline keeps at least a toolbar, a ruler and a few rows (the rest scroll).
  const float timeline_h = std::min(std::clamp(height * 0.40f, 150.0f, 278.0f), middle);
  const float top_h = middle - timeline_h;
  const float right_w = std::min(std::min(std::max(500.0f, width * 0.42f), width * 0.6f), width);
  const float view_w = width - right_w;
  l.menu = {0, 0, width, menu_h};
  l.timeline = {0, menu_h + top_h, width, timeline_h};
  l.status = {0, height - status_h, width, status_h};
  // The jump panel under the curve editor while that leaves the curves room for their
  // toolbar, key fields and a plot; on a short window it goes under the viewport instead.
  const float jump_h = std::min(158.0f, top_h * 0.45f);
  if (top_h - jump_h >= 240.0f || view_w < 1.0f) {
    l.viewport = {0, menu_h, view_w, top_h};
    l.curves = {view_w, menu_h, right_w, top_h - jump_h};
    l.jump = {view_w, menu_h + top_h - jump_h, right_w, jump_h};
  } else {
    const float left_jump_h = std::min(150.0f, top_h * 0.5f);
    l.viewport = {0, menu_h, view_w, top_h - left_jump_h};
    l.jump = {0, menu_h + top_h - left_jump_h, view_w, left_jump_h};
    l.curves = {view_w, menu_h, right_w, top_h};
  }
  return l;
}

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
  const ImGuiIO& io = ImGui::GetIO();
  // The performer: framed on request (shift+F), followed (C) with smoothing.
  if (ui.pose_valid) {
    const render::OrbitCamera framed = render::frame_performer(ui.pose.model, ui.pose.lion_head.matrix(), ui.camera, aspect);
    if (ui.frame_performer_request) {
      ui.camera = framed;
      ui.follower.primed = false;
      ui.frame_performer_request = false;
    }
    if (ui.follow) ui.follower.step(ui.camera, framed, io.DeltaTime, false);
    else ui.follower.primed = false;
    render::keep_above_floor(ui.camera);
  }

  // Camera: left drag orbits, right/middle drag pans, wheel zooms; numpad 4/6/8/2 and +/-.
  ImGui::InvisibleButton("##view", ImVec2(std::max(size.x, 1.0f), std::max(size.y, 1.0f)),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  // Stage mode and pole picking (ui/stage_viewport.cpp) may take the left button.
  const bool stage_took = stage_viewport_input(ui, o, size);
  if (ImGui::IsItemActive()) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left) && !ui.grab && !stage_took) ui.camera.orbit(-io.MouseDelta.x * 0.008f, io.MouseDelta.y * 0.008f);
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
      if (key_pressed(GLFW_KEY_KP_DECIMAL)) ui.frame_performer_request = true;
    }
  }

  // Overlays: pole labels, onion skin, trails, the highlighted effector, the playhead's time.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const glm::mat4 view_proj = ui.camera.projection(aspect) * ui.camera.view();
  auto project = [&](const glm::vec3& p, ImVec2& out) {
    const glm::vec4 c = view_proj * glm::vec4(p, 1.0f);
    if (c.w <= 1e-4f) return false;
    out = ImVec2(o.x + (c.x / c.w * 0.5f + 0.5f) * size.x, o.y + (c.y / c.w * 0.5f + 0.5f) * size.y);
    return out.x >= o.x && out.y >= o.y && out.x < o.x + size.x && out.y < o.y + size.y;
  };
  auto polyline = [&](const std::vector<glm::vec3>& points, ImU32 color, float thickness) {
    std::vector<ImVec2>& px = ui.overlay_points;
    px.clear();
    for (const glm::vec3& p : points) {
      ImVec2 s;
      const glm::vec4 c = view_proj * glm::vec4(p, 1.0f);
      if (c.w <= 1e-4f) continue;
      s = ImVec2(o.x + (c.x / c.w * 0.5f + 0.5f) * size.x, o.y + (c.y / c.w * 0.5f + 0.5f) * size.y);
      px.push_back(s);
    }
    if (px.size() >= 2) dl->AddPolyline(px.data(), static_cast<int>(px.size()), color, ImDrawFlags_None, thickness);
  };
  ImGui::PushClipRect(o, ImVec2(o.x + size.x, o.y + size.y), true);
  // Pole ids at the poles' feet (at the top they would cover the performer's legs).
  for (const Pole& p : m.doc.poles) {
    ImVec2 s;
    if (!project(pole_label_anchor(p), s)) continue;
    char label[16];
    std::snprintf(label, sizeof label, "%d", p.id);
    const ImVec2 ts = ImGui::CalcTextSize(label);
    dl->AddRectFilled(ImVec2(s.x - ts.x * 0.5f - 3, s.y + 2), ImVec2(s.x + ts.x * 0.5f + 3, s.y + ts.y + 4), IM_COL32(20, 20, 24, 170), 3.0f);
    dl->AddText(ImVec2(s.x - ts.x * 0.5f, s.y + 3), IM_COL32(255, 240, 200, 255), label);
  }
  draw_stage_overlay(ui, dl, o, size);
  // Onion skin: stick figures of the poses at the neighbouring keys (earlier blue, later green).
  if (ui.onion_skin && ui.pose_valid) {
    const uint64_t rev = m.history.revision();
    if (ui.onion_revision != rev || ui.onion_time != m.view.playhead) {
      ui.ghosts = onion_skin(m, ui.skeleton, 1);
      ui.onion_revision = rev;
      ui.onion_time = m.view.playhead;
    }
    const auto parents = ui.skeleton.parents();
    for (const GhostPose& g : ui.ghosts) {
      const ImU32 col = g.time < m.view.playhead ? IM_COL32(110, 170, 255, 170) : IM_COL32(130, 235, 130, 170);
      for (size_t j = 0; j < g.joints.size() && j < parents.size(); ++j) {
        if (parents[j] < 0) continue;
        ImVec2 a, b;
        const bool ina = project(g.joints[j], a), inb = project(g.joints[static_cast<size_t>(parents[j])], b);
        if (ina || inb) dl->AddLine(a, b, col, 2.0f);
      }
    }
  }
  // Motion trails of the feet and the lion head.
  if (ui.motion_trails) {
    const auto [t0, t1] = trail_range(m);
    update_trails(ui.trails, m, ui.skeleton, t0, t1);
    polyline(ui.trails.left_foot, IM_COL32(90, 200, 255, 220), 1.5f);
    polyline(ui.trails.right_foot, IM_COL32(255, 120, 200, 220), 1.5f);
    polyline(ui.trails.lion_head, IM_COL32(255, 210, 70, 230), 2.0f);
  }
  ui.marker_line = false;
  if (m.selection.active) {
    if (auto marker = effector_marker(m, *m.selection.active, ui.pose_valid ? &ui.pose : nullptr)) {
      ImVec2 s;
      const bool visible = project(marker->at_key, s);
      const Key& k = m.doc.timeline.track(m.selection.active->track).keys[static_cast<size_t>(m.selection.active->index)];
      ImVec2 now;
      // The playhead is elsewhere: a dashed line from where the effector is now to where
      // the key puts it, so the ring away from the body says what it is.
      if (marker->now && project(*marker->now, now)) {
        const float dx = s.x - now.x, dy = s.y - now.y, len = std::sqrt(dx * dx + dy * dy);
        for (float d = 0.0f; d < len; d += 8.0f) {
          const float e = std::min(d + 4.0f, len);
          dl->AddLine(ImVec2(now.x + dx * d / len, now.y + dy * d / len), ImVec2(now.x + dx * e / len, now.y + dy * e / len),
                      IM_COL32(255, 230, 60, 200), 1.5f);
        }
        dl->AddCircleFilled(now, 3.0f, IM_COL32(255, 230, 60, 255), 8);
        ui.marker_line = true;
      }
      if (visible) {
        dl->AddCircle(s, 9.0f, IM_COL32(255, 230, 60, 255), 20, 2.0f);
        char label[96];
        std::snprintf(label, sizeof label, "%s %s @ %.2fs%s", std::string(track_name(m.selection.active->track)).c_str(),
                      std::string(poser_name(k.poser)).c_str(), k.time, marker->now ? " (the key; playhead elsewhere)" : "");
        dl->AddText(ImVec2(s.x + 12, s.y - 7), IM_COL32(255, 230, 60, 255), label);
      }
    }
  }
  char info[128];
  char speed[32] = "";
  if (m.view.speed != 1.0) std::snprintf(speed, sizeof speed, "   %gx", m.view.speed);
  std::snprintf(info, sizeof info, "frame %d   %.3f s%s%s%s%s", m.view.frame(), m.view.playhead, m.view.playing ? "   playing" : "", speed,
                m.view.has_range() ? "   preview range" : "", ui.follow ? "   camera follows" : "");
  dl->AddText(ImVec2(o.x + 8, o.y + 6), IM_COL32(255, 255, 255, 230), info);
  dl->AddText(ImVec2(o.x + 8, o.y + size.y - 20), IM_COL32(220, 220, 230, 160),
              "drag: orbit  right drag: pan  wheel: zoom  F: stage  shift+F: performer  C: follow  F1: keys");
  ImGui::PopClipRect();
  ImGui::End();
}

void draw_jump_panel(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!begin_panel("Jump", ui.layout.jump)) return;  // scrolls when its lines do not fit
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
  ImGui::PushItemWidth(std::min(230.0f, ImGui::GetContentRegionAvail().x - 60.0f));
  if (ImGui::BeginCombo("##jump", label)) {
    for (size_t i = 0; i < jumps.size(); ++i) {
      std::snprintf(label, sizeof label, "jump %zu: pole %d -> %d  (%.2f s)", i, jumps[i].from_pole, jumps[i].to_pole, jumps[i].takeoff);
      if (ImGui::Selectable(label, static_cast<int>(i) == j)) m.selection.jump = static_cast<int>(i);
    }
    ImGui::EndCombo();
  }
  ImGui::PopItemWidth();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The jump shown here (or click its span in the timeline's jumps row)");
  same_line_if_fits(50);
  if (ImGui::SmallButton("Go to")) m.view.scrub_to(span.anticipate_start, m.duration(), true);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Move the playhead to the start of this jump's anticipation");
  const JumpStatus st = static_cast<size_t>(j) < m.jumps.size() ? m.jumps[static_cast<size_t>(j)] : JumpStatus{};
  const int item = span.routine_index;
  // First what the jump does (or why it cannot), wrapped at the panel's edge so a long
  // line (the unreachable message) never runs past it; then the sliders that change it.
  ImGui::PushTextWrapPos(0.0f);
  if (st.reachable) {
    ImGui::Text("R %.3f m   dh %+.3f m   theta %.1f deg   H %.3f m   T %.3f s", st.distance, st.rise, st.theta * kRadToDeg,
                st.apex, st.flight_time);
    ImGui::TextDisabled("takeoff %.3f s  landing %.3f s   least V0 %.2f m/s", span.takeoff, span.landing, st.least_v0);
    ui.jump_text = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
  } else {
    ImGui::TextColored(ImVec4(1.0f, 0.35f, 0.3f, 1.0f), "UNREACHABLE: %s", st.problem.c_str());
    ui.jump_text = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
    if (st.least_v0 > 0.0) {
      std::snprintf(label, sizeof label, "Use least V0 + 2%% (%.2f m/s)", st.least_v0 * 1.02);
      if (ImGui::Button(label) && item >= 0) {
        set_jump(m, j, {static_cast<float>(st.least_v0 * 1.02), m.doc.routine[static_cast<size_t>(item)].jump.high_arc});
      }
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Set V0 just above the least speed that reaches the landing pole");
    }
  }
  ImGui::PopTextWrapPos();
  if (item >= 0 && static_cast<size_t>(item) < m.doc.routine.size()) {
    JumpParams p = m.doc.routine[static_cast<size_t>(item)].jump;
    ImGui::PushItemWidth(std::min(200.0f, ImGui::GetContentRegionAvail().x - 60.0f));
    float v0 = p.v0;
    const bool v_changed = ImGui::SliderFloat("V0 m/s", &v0, 0.5f, 12.0f, "%.2f");
    if (ImGui::IsItemActivated()) ui.jump_merge = next_merge_id();
    if (v_changed && v0 > 0.0f) set_jump(m, j, {v0, p.high_arc}, ui.jump_merge);
    ui.v0_slider = item_rect();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Launch speed: the flight retimes to it while the landing pole is reachable");
    int arc = p.high_arc ? 1 : 0;
    same_line_if_fits(ImGui::CalcTextSize("low arc").x + 30.0f);
    bool arc_changed = ImGui::RadioButton("low arc", &arc, 0);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The flatter of the two arcs that reach the landing pole (shorter flight)");
    same_line_if_fits(ImGui::CalcTextSize("high arc").x + 30.0f);
    arc_changed |= ImGui::RadioButton("high arc", &arc, 1);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The steeper arc (higher apex, longer flight)");
    if (arc_changed) set_jump(m, j, {p.v0, arc == 1});
    float g = static_cast<float>(m.doc.g);
    const bool g_changed = ImGui::DragFloat("g m/s2", &g, 0.02f, 0.5f, 30.0f, "%.2f");
    if (ImGui::IsItemActivated()) ui.jump_merge = next_merge_id();
    if (g_changed && g > 0.0f) set_gravity(m, g, ui.jump_merge);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Gravity of the whole performance: every reachable jump retimes");
    ImGui::PopItemWidth();
  }
  ui.jump_content_bottom = ImGui::GetItemRectMax().y;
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

// Every shortcut, for the Help > Keys overlay (and the README).
struct ShortcutLine {
  const char* keys;
  const char* what;
};
constexpr ShortcutLine kShortcuts[] = {
    {"Space", "play / pause (in the preview range when set)"},
    {"Left / Right", "previous / next frame (held: repeats)"},
    {"Up / Down", "previous / next key on any track"},
    {"[  /  ]", "preview range: in / out point at the playhead"},
    {"\\", "clear the preview range"},
    {",  /  .", "playback slower / faster (0.25x to 2x)"},
    {"I", "insert a key on the selected track at the playhead"},
    {"X / Delete", "delete the selected keys"},
    {"G", "grab: the selected keys follow the mouse; click or Enter confirms, Esc cancels"},
    {"A / Alt+A", "select all keys / none"},
    {"Ctrl+C / Ctrl+V", "copy the selected keys / paste them at the playhead"},
    {"Ctrl+Z / Ctrl+Shift+Z, Ctrl+Y", "undo / redo"},
    {"Ctrl+S / Ctrl+Q", "save / quit (asks when there are unsaved edits)"},
    {"Home", "frame the whole routine in the timeline and the track in the curve plot"},
    {"F / Shift+F", "frame the stage / the performer"},
    {"C", "camera follows the performer (smoothed)"},
    {"O / Shift+T", "onion skin (ghosts at the neighbouring keys) / motion trails (feet, lion head)"},
    {"T", "tap tempo: press on the beat (the tempo from the second tap on; while playing at 1x the taps also place the bar lines)"},
    {"F1", "this list"},
    {"Esc", "close a menu, a dialog or this list; cancel a grab"},
    {"Mouse: viewport", "drag orbit, right / middle drag pan, wheel zoom; numpad 4 6 8 2 orbit, +/- zoom, . frame performer"},
    {"Mouse: timeline", "click / shift+click select, drag retime (ctrl: no snapping), drag empty space box select, wheel zoom, shift+wheel or middle drag pan, drag the ruler to scrub"},
    {"Mouse: curve plot", "drag a key point: time and value (shift: one axis, ctrl: no snapping); drag a handle (shift: one axis); ctrl+click adds a key; wheel zooms time"},
};

void draw_keys_overlay(EditorUi& ui) {
  if (!ui.show_keys) return;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(300, 100), ImVec2(display.x - 20, display.y - 20));
  ImGui::SetNextWindowBgAlpha(0.96f);
  if (ImGui::Begin("Keys (F1 or Esc closes)", &ui.show_keys, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
      for (const ShortcutLine& s : kShortcuts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.4f, 1.0f), "%s", s.keys);
        ImGui::TableNextColumn();
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 520.0f);
        ImGui::TextUnformatted(s.what);
        ImGui::PopTextWrapPos();
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

void handle_shortcuts(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const ImGuiIO& io = ImGui::GetIO();
  const double duration = m.duration();
  const std::vector<KeyTap> taps = std::move(ui.taps);
  ui.taps.clear();
  auto tapped = [&](int key) {
    for (const KeyTap& t : taps) {
      if (t.key == key && !t.repeat) return true;
    }
    return false;
  };
  // G grab runs over frames: the keys follow the mouse until a click or Enter confirms
  // it, Esc or a right click cancels it.
  if (ui.grab) {
    const double delta = (io.MousePos.x - ui.grab_mouse_x) / m.view.pixels_per_second;
    drag_keys(m, ui.key_drag, beat_snapped_delta(ui, ui.key_drag, delta, io.KeyCtrl), io.KeyCtrl || beat_snapping(ui, io.KeyCtrl));
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) || tapped(GLFW_KEY_ENTER) || tapped(GLFW_KEY_KP_ENTER)) {
      end_drag(m);
      ui.grab = false;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || tapped(GLFW_KEY_ESCAPE)) {
      cancel_grab(ui);
    }
    return;
  }
  // A dialog has the keyboard; a text field too.
  if (io.WantTextInput || ImGui::GetTopMostPopupModal() != nullptr) return;
  // An open menu (a popup that is not a dialog): Esc closes it; every other shortcut still
  // works under it (space plays, the arrows step).
  if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId) && tapped(GLFW_KEY_ESCAPE)) {
    ImGui::ClosePopupsOverWindow(nullptr, false);
    return;
  }
  if (ui.show_keys && tapped(GLFW_KEY_ESCAPE)) ui.show_keys = false;
  for (const KeyTap& t : taps) {
    const bool ctrl = (t.mods & GLFW_MOD_CONTROL) != 0, shift = (t.mods & GLFW_MOD_SHIFT) != 0, alt = (t.mods & GLFW_MOD_ALT) != 0;
    if (ctrl) {
      switch (t.key) {
        case GLFW_KEY_Z: shift ? redo(m) : undo(m); break;
        case GLFW_KEY_Y: redo(m); break;
        default: break;
      }
      if (t.repeat) continue;
      switch (t.key) {
        case GLFW_KEY_S: request_save(ui); break;
        case GLFW_KEY_Q:
          if (m.dirty()) ui.ask_close = true;
          else ui.quit = true;
          break;
        case GLFW_KEY_C: copy_selected(m); break;
        case GLFW_KEY_V: paste(m, m.view.playhead); break;
        default: break;
      }
      continue;
    }
    // Keys that repeat while held.
    switch (t.key) {
      case GLFW_KEY_LEFT: m.view.step_frames(-1, duration); break;
      case GLFW_KEY_RIGHT: m.view.step_frames(1, duration); break;
      case GLFW_KEY_UP:
      case GLFW_KEY_DOWN:
        if (auto k = adjacent_key_time(m.doc, m.view.playhead, t.key == GLFW_KEY_UP ? -1 : +1)) {
          m.view.playing = false;
          m.view.playhead = std::clamp(*k, 0.0, std::max(duration, 0.0));
        }
        break;
      default: break;
    }
    if (t.repeat) continue;
    switch (t.key) {
      case GLFW_KEY_SPACE: m.view.toggle_play(duration); break;
      case GLFW_KEY_I: insert_key(m, m.selection.track, m.view.playhead); break;
      case GLFW_KEY_X:
      case GLFW_KEY_DELETE: delete_selected(m); break;
      case GLFW_KEY_HOME: frame_all(ui); break;
      case GLFW_KEY_A:
        if (alt) m.selection.clear();
        else m.selection.select_all(m.doc);
        break;
      case GLFW_KEY_F:
        if (shift) ui.frame_performer_request = true;
        else ui.camera_framed = false, ui.follow = false;
        break;
      case GLFW_KEY_C: ui.follow = !ui.follow; break;
      case GLFW_KEY_O: ui.onion_skin = !ui.onion_skin; break;
      case GLFW_KEY_T:
        if (shift) ui.motion_trails = !ui.motion_trails;
        else tap_tempo(ui, t.time);
        break;
      case GLFW_KEY_F1: ui.show_keys = !ui.show_keys; break;
      case GLFW_KEY_LEFT_BRACKET: m.view.set_in(m.view.playhead, duration); break;
      case GLFW_KEY_RIGHT_BRACKET: m.view.set_out(m.view.playhead, duration); break;
      case GLFW_KEY_BACKSLASH: m.view.clear_range(); break;
      case GLFW_KEY_COMMA:
      case GLFW_KEY_PERIOD: {
        static constexpr double kSpeeds[] = {0.25, 0.5, 0.75, 1.0, 1.5, 2.0};
        size_t i = 0;
        while (i + 1 < std::size(kSpeeds) && kSpeeds[i] < m.view.speed - 1e-9) ++i;
        if (t.key == GLFW_KEY_COMMA && i > 0) --i;
        else if (t.key == GLFW_KEY_PERIOD && kSpeeds[i] <= m.view.speed + 1e-9 && i + 1 < std::size(kSpeeds)) ++i;
        m.view.set_speed(kSpeeds[i]);
        break;
      }
      case GLFW_KEY_G:
        if (ui.gesture == TimelineGesture::none) {
          ui.grab_revision = m.history.revision();
          if (begin_key_drag(m, ui.key_drag, m.ripple)) {
            ui.grab = true;
            ui.grab_mouse_x = io.MousePos.x;
            m.status = "grab: move the mouse, click or Enter to confirm, Esc to cancel (ctrl: no snapping)";
          }
        }
        break;
      default: break;
    }
  }
}

}  // namespace meihua::ui
