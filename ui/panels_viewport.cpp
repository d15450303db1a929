// The viewport panel: the overlays drawn over the 3D image (stage, onion skin, motion
// trails, markers) and the camera input.
#include "ui/editor_ui.h"
#include "ui/onion.h"
#include "ui/panels_routine.h"
#include "ui/scene_frame.h"

#include <GLFW/glfw3.h>
#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {

bool key_pressed(int glfw_key, bool repeat = false) { return ImGui::IsKeyPressed(glfw_key, repeat); }

}  // namespace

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

}  // namespace meihua::ui
