// The viewport's stage mode and pole picking: clicks become rays (ui/stage_pick.h), rays
// become commands (ui/routine_commands.h, ui/direct_state.h).
#include "ui/direct_state.h"
#include "ui/panels_routine.h"

#include <GLFW/glfw3.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <tuple>

namespace meihua::ui {
namespace {

constexpr float kPickSlack = 0.06f;  // metres: thin poles are easier to hit
constexpr float kNewPoleRadius = 0.15f;

// Deletes the selected pole, or (when the start or the routine stands on it) opens the
// Stage panel's question: which items use it, delete them too or keep them red.
void request_delete_pole(EditorUi& ui, EditorModel& m, DirectState& s) {
  const int id = s.selected_pole;
  const std::string users = pole_users(m.doc, id);
  if (users.empty()) {
    if (delete_pole(m, id)) m.status = "deleted pole " + std::to_string(id);
    return;
  }
  s.confirm_delete = id;
  ui.panels.stage_open = true;
  m.status = "pole " + std::to_string(id) + " is used by " + users + ": answer in the Stage panel";
}

}  // namespace

void note_direct_rect(EditorUi& ui, const std::string& name) { ui.panels.direct_rects[name] = item_rect(); }

bool stage_viewport_input(EditorUi& ui, ImVec2 o, ImVec2 size) {
  EditorModel& m = *ui.model;
  DirectState& s = ui.panels.direct;
  ViewportDrag& d = ui.panels.viewport_drag;
  s.prune(m.doc);
  const ImGuiIO& io = ImGui::GetIO();
  const glm::vec2 sz(std::max(size.x, 1.0f), std::max(size.y, 1.0f));
  const glm::vec2 mouse(io.MousePos.x - o.x, io.MousePos.y - o.y);
  const PickRay ray = viewport_ray(ui.camera, mouse, sz);
  const bool hovered = ImGui::IsItemHovered();
  PoleHit hit;  // id -1: none
  if (hovered || d.pressed) {
    if (const auto h = pick_pole(ray, m.doc.poles, kPickSlack)) hit = *h;
  }
  const bool on_pole = hit.id >= 0;
  ui.panels.viewport_seen.hovered_pole = hovered ? hit.id : -1;
  const bool picking = s.pick != PolePick::none;
  if (picking && hovered && (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || ImGui::IsKeyPressed(GLFW_KEY_ESCAPE))) {
    end_pole_pick(m, s);
    return false;
  }
  if (!s.stage_mode && !picking && !d.pressed) return false;

  // Delete over the viewport in stage mode, with no keys selected (those go first): the
  // selected pole; when the routine stands on it, the Stage panel asks.
  if (s.stage_mode && hovered && !io.WantTextInput && m.selection.keys.empty() && ImGui::IsKeyPressed(GLFW_KEY_DELETE, false) &&
      m.doc.find_pole(s.selected_pole)) {
    request_delete_pole(ui, m, s);
  }

  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ui.grab) {
    d = {};
    d.pressed = true;
    d.press = io.MousePos;
    if (on_pole && picking) {
      pick_pole_click(m, s, hit.id);
      d.pressed = false;
      return true;
    }
    if (on_pole && s.stage_mode) {
      s.selected_pole = hit.id;
      s.confirm_delete = -1;
      const Pole* p = m.doc.find_pole(hit.id);
      d.pole = hit.id;
      d.plane_y = hit.at.y;
      d.offset = p->ground - glm::vec2(hit.at.x, hit.at.z);
      d.merge = next_merge_id();
      char buf[96];
      std::snprintf(buf, sizeof buf, "pole %d: drag to move it; height and radius in the Stage panel", hit.id);
      m.status = buf;
    }
  }
  if (!d.pressed) return false;
  const float dx = io.MousePos.x - d.press.x, dy = io.MousePos.y - d.press.y;
  if (std::sqrt(dx * dx + dy * dy) > 3.0f) d.moved = true;
  if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    if (d.pole >= 0 && d.moved) {
      if (const auto at = ray_plane(ray, d.plane_y)) {
        const glm::vec2 to = *at + d.offset;
        const Pole* p = m.doc.find_pole(d.pole);
        if (p && glm::length(to - p->ground) > 0.002f) move_pole(m, d.pole, to, d.merge);
      }
    }
    return d.pole >= 0;
  }
  // Released.
  const bool was_pole = d.pole >= 0;
  const bool click = !d.moved;
  d.pressed = false;
  d.pole = -1;
  if (!was_pole && click && s.stage_mode && hovered && s.pick == PolePick::none) {
    // A click on the floor adds a pole there.
    if (const auto at = ray_plane(ray, 0.0f)) {
      if (const auto other = overlapping_pole(m.doc.poles, *at, kNewPoleRadius)) {
        m.status = "add pole: its top disc would overlap pole " + std::to_string(*other) + "'s";
      } else {
        float height = 1.5f;
        if (const Pole* sel = m.doc.find_pole(s.selected_pole)) height = sel->height;
        int id = -1;
        if (add_pole(m, *at, height, kNewPoleRadius, &id)) {
          s.selected_pole = id;
          char buf[96];
          std::snprintf(buf, sizeof buf, "added pole %d at (%.2f, %.2f), %.2f m high", id, at->x, at->y, height);
          m.status = buf;
        }
      }
    } else {
      m.status = "add pole: click the floor (below the horizon)";
    }
  }
  return was_pole;
}

void draw_stage_overlay(EditorUi& ui, ImDrawList* dl, ImVec2 o, ImVec2 size) {
  EditorModel& m = *ui.model;
  DirectState& s = ui.panels.direct;
  ViewportSeen& v = ui.panels.viewport_seen;
  v.o = o;
  v.size = size;
  v.camera = ui.camera;
  const glm::vec2 sz(std::max(size.x, 1.0f), std::max(size.y, 1.0f));
  auto ring = [&](const Pole& p, ImU32 col, float thickness) {
    const int n = 28;
    ImVec2 pts[n];
    int k = 0;
    for (int i = 0; i < n; ++i) {
      const float a = 6.2831853f * static_cast<float>(i) / n;
      const glm::vec3 w(p.ground.x + std::cos(a) * (p.radius + 0.03f), p.height + 0.01f, p.ground.y + std::sin(a) * (p.radius + 0.03f));
      if (const auto px = viewport_point(ui.camera, w, sz)) pts[k++] = ImVec2(o.x + px->x, o.y + px->y);
    }
    if (k == n) dl->AddPolyline(pts, n, col, ImDrawFlags_Closed, thickness);
  };
  for (const Pole& p : m.doc.poles) {
    if (p.id == s.selected_pole && (s.stage_mode || ui.panels.stage_open)) ring(p, IM_COL32(80, 220, 255, 255), 2.5f);
    else if (p.id == v.hovered_pole && (s.stage_mode || s.pick != PolePick::none)) ring(p, IM_COL32(255, 255, 255, 200), 1.5f);
    if (s.pick != PolePick::none && p.id == s.pick_left) ring(p, IM_COL32(120, 255, 120, 255), 2.5f);
  }
  // The plan: where each move ends (its stance's poles), numbered.
  if (s.has_plan && s.plan.feasible) {
    for (size_t i = 0; i < s.plan.moves.size(); ++i) {
      const RoutineItem& it = s.plan.moves[i].item;
      const Pole* l = m.doc.find_pole(it.left_pole);
      const Pole* r = m.doc.find_pole(it.right_pole);
      if (!l || !r) continue;
      const auto px = viewport_point(ui.camera, 0.5f * (l->top() + r->top()) + glm::vec3(0.0f, 0.05f, 0.0f), sz);
      if (!px) continue;
      const ImVec2 at(o.x + px->x, o.y + px->y);
      dl->AddCircleFilled(at, 4.0f, IM_COL32(90, 230, 255, 255), 10);
      char label[48];
      std::snprintf(label, sizeof label, "%zu %s", i + 1, it.name.c_str());
      dl->AddText(ImVec2(at.x + 6, at.y - 16), IM_COL32(150, 240, 255, 255), label);
    }
  }
  const char* hint = nullptr;
  if (s.pick == PolePick::item_poles) hint = s.pick_left < 0 ? "click the left foot's pole" : "click the right foot's pole";
  else if (s.pick == PolePick::route_goal) hint = s.pick_left < 0 ? "click the goal pole (left foot)" : "click the goal pole for the right foot (Esc: both on the first)";
  else if (s.stage_mode) hint = "stage mode: click the floor to add a pole, drag a pole to move it";
  if (hint) dl->AddText(ImVec2(o.x + 8, o.y + size.y - 40), IM_COL32(150, 240, 255, 255), hint);
}

void draw_stage_toolbar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  DirectState& s = ui.panels.direct;
  const Rect& vp = ui.layout.viewport;
  if (vp.w < 50 || vp.h < 50) return;
  ImGui::SetNextWindowPos(ImVec2(vp.x + vp.w - 8, vp.y + 8), ImGuiCond_Always, ImVec2(1.0f, 0.0f));
  ImGui::SetNextWindowBgAlpha(0.75f);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoMove |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoFocusOnAppearing | ImGuiWindowFlags_NoNav;
  if (!ImGui::Begin("##stage_tools", nullptr, flags)) {
    ImGui::End();
    return;
  }
  if (ImGui::Checkbox("Stage mode", &s.stage_mode)) {
    if (s.stage_mode) m.status = "stage mode: click the floor to add a pole, drag a pole to move it";
  }
  note_direct_rect(ui, "stage_mode");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Click the floor to add a pole, drag a pole to move it (Stage panel: height, radius)");
  if (s.stage_mode && m.doc.find_pole(s.selected_pole)) {
    ImGui::SameLine();
    char label[48];
    std::snprintf(label, sizeof label, "Delete pole %d", s.selected_pole);
    if (ImGui::SmallButton(label)) request_delete_pole(ui, m, s);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("Delete the selected pole (or Delete over the viewport)");
    note_direct_rect(ui, "delete_pole");
  }
  if (s.pick != PolePick::none) {
    if (ImGui::SmallButton("Cancel pick")) end_pole_pick(m, s);
    note_direct_rect(ui, "cancel_pick");
  }
  if (s.has_plan && s.plan.feasible) {
    ImGui::Text("plan: %zu moves, %.2f s", s.plan.moves.size(), s.plan.duration);
    ImGui::SameLine();
    if (ImGui::SmallButton(s.plan_first == s.plan_end ? "Accept (append)" : "Accept (replace)")) accept_plan(m, s);
    note_direct_rect(ui, "accept_plan");
    ImGui::SameLine();
    if (ImGui::SmallButton("Discard")) discard_plan(s);
    note_direct_rect(ui, "discard_plan");
  }
  ImGui::End();
}

std::string direct_geometry(EditorUi& ui, float k) {
  const EditorModel& m = *ui.model;
  const DirectState& s = ui.panels.direct;
  const ViewportSeen& v = ui.panels.viewport_seen;
  std::string text;
  char line[768];
  for (const auto& [name, r] : ui.panels.direct_rects) {
    std::snprintf(line, sizeof line, "geometry direct rect %s %.1f %.1f %.1f %.1f\n", name.c_str(), r.x * k, r.y * k, (r.x + r.w) * k,
                  (r.y + r.h) * k);
    text += line;
  }
  ui.panels.direct_rects.clear();
  // The viewport's view-projection (column-major) and region in window pixels: a floor
  // point's pixel is o + (ndc * 0.5 + 0.5) * size.
  const glm::vec2 sz(std::max(v.size.x, 1.0f), std::max(v.size.y, 1.0f));
  const glm::mat4 vp = v.camera.projection(sz.x / sz.y) * v.camera.view();
  std::string mat;
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) {
      std::snprintf(line, sizeof line, " %.9g", vp[c][r]);
      mat += line;
    }
  }
  std::snprintf(line, sizeof line, "geometry direct viewport %.3f %.3f %.3f %.3f vp%s\n", v.o.x * k, v.o.y * k, sz.x * k, sz.y * k,
                mat.c_str());
  text += line;
  for (const Pole& p : m.doc.poles) {
    if (const auto px = viewport_point(v.camera, p.top(), sz)) {
      std::snprintf(line, sizeof line, "geometry direct pole %d %.1f %.1f at %.4f %.4f %.4f\n", p.id, (v.o.x + px->x) * k,
                    (v.o.y + px->y) * k, p.ground.x, p.ground.y, p.height);
      text += line;
    }
  }
  GeometryProblemCache& cache = ui.panels.geometry_problem;
  const auto key = std::make_tuple(m.history.revision(), m.history.size(), m.doc.routine.size(), m.doc.poles.size(), m.path);
  if (key != cache.key) {
    cache.problem = current_problem(m);
    cache.key = key;
  }
  const ItemProblem& problem = cache.problem;
  std::snprintf(line, sizeof line,
                "geometry direct state poles %zu routine %zu stage_mode %d pick %d pick_left %d selected_pole %d items %d items_last %d plan %d "
                "moves %zu problem %d path %s dirty %d playing %d playhead %.3f duration %.3f\n",
                m.doc.poles.size(), m.doc.routine.size(), s.stage_mode ? 1 : 0, static_cast<int>(s.pick), s.pick_left, s.selected_pole,
                s.item_first, s.item_last, s.has_plan && s.plan.feasible ? 1 : 0, s.has_plan ? s.plan.moves.size() : 0,
                problem.index, m.path.empty() ? "-" : m.path.c_str(), m.dirty() ? 1 : 0, m.view.playing ? 1 : 0, m.view.playhead,
                m.duration());
  text += line;
  return text;
}

}  // namespace meihua::ui
