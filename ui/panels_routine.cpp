#include "ui/panels_routine.h"

#include "core/stage_layout.h"
#include "ui/routine_commands.h"

#include <algorithm>
#include <cstdio>

namespace meihua::ui {
namespace {

struct RoutinePanel {
  int selected = -1;
  int goal[2] = {0, 0};
  float max_v0 = 5.0f;
  RouteResult plan;
  bool has_plan = false;
  uint64_t merge = 0;
};
RoutinePanel& panel() {
  static RoutinePanel p;
  return p;
}

const char* kActions[] = {"AS1 stand", "AS2 step forward", "AS3 step back", "AS4 triangle step", "AS5 side step",
                          "AS6 turn"};
const char* kGestures[] = {"HA1", "HA2", "HA3", "HA4", "HA5"};

std::string item_label(const RoutineItem& it, size_t i) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%2zu  %-7s %-8s L %3d R %3d", i, std::string(routine_kind_name(it.kind)).c_str(),
                it.name.c_str(), it.left_pole, it.right_pole);
  std::string s = buf;
  if (it.kind == RoutineItem::Kind::jump) {
    std::snprintf(buf, sizeof buf, "  v0 %.2f %s", it.jump.v0, it.jump.high_arc ? "high" : "low");
    s += buf;
  }
  if (it.beats > 0) {
    std::snprintf(buf, sizeof buf, "  %.2f beats", it.beats);
    s += buf;
  }
  return s;
}

}  // namespace

bool& routine_panel_open() {
  static bool open = false;
  return open;
}
bool& stage_panel_open() {
  static bool open = false;
  return open;
}

void draw_routine_view_menu_items(EditorUi&) {
  ImGui::Separator();
  ImGui::MenuItem("Routine panel", nullptr, &routine_panel_open());
  ImGui::MenuItem("Stage panel", nullptr, &stage_panel_open());
}

void draw_new_stage_menu_items(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!ImGui::BeginMenu("New stage")) return;
  const char* layouts[] = {"empty", "competition", "line:8", "grid:4x4", "random:30"};
  for (const char* l : layouts) {
    if (!ImGui::MenuItem(l)) continue;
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
    ui.camera_framed = false;
    routine_panel_open() = stage_panel_open() = true;
    m.status = std::string("new stage (") + l + "): File > Save as... to keep it";
  }
  ImGui::EndMenu();
}

void draw_routine_panel(EditorUi& ui) {
  if (!routine_panel_open()) return;
  EditorModel& m = *ui.model;
  RoutinePanel& p = panel();
  ImGui::SetNextWindowPos(ImVec2(ui.layout.curves.x + 20, ui.layout.curves.y + 30), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(430, 360), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Routine", &routine_panel_open())) {
    ImGui::End();
    return;
  }
  auto& routine = m.doc.routine;
  if (p.selected >= static_cast<int>(routine.size())) p.selected = static_cast<int>(routine.size()) - 1;
  // The first item that does not generate, recomputed when the document changes.
  static uint64_t seen_revision = ~uint64_t{0};
  static const Performance* seen_doc = nullptr;
  static ItemProblem problem;
  if (seen_revision != m.history.revision() || seen_doc != &m.doc || m.history.size() == 0) {
    problem = first_problem(m.doc, routine);
    seen_revision = m.history.revision();
    seen_doc = &m.doc;
  }
  ImGui::BeginChild("items", ImVec2(0, 160), true);
  for (size_t i = 0; i < routine.size(); ++i) {
    const bool bad = problem.index == static_cast<int>(i);
    if (bad) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 80, 80, 255));
    if (ImGui::Selectable(item_label(routine[i], i).c_str(), p.selected == static_cast<int>(i))) {
      p.selected = static_cast<int>(i);
    }
    if (bad && ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n%s", problem.reason.c_str(), problem.fix.c_str());
    if (bad) ImGui::PopStyleColor();
    // Drag to reorder.
    if (ImGui::IsItemActive() && !ImGui::IsItemHovered()) {
      const float dy = ImGui::GetMouseDragDelta(0).y;
      const int to = static_cast<int>(i) + (dy < 0 ? -1 : 1);
      if (to >= 0 && to < static_cast<int>(routine.size()) && std::abs(dy) > ImGui::GetTextLineHeight()) {
        if (move_routine_item(m, i, static_cast<size_t>(to))) p.selected = to;
        ImGui::ResetMouseDragDelta();
      }
    }
  }
  ImGui::EndChild();
  const size_t at = p.selected < 0 ? routine.size() : static_cast<size_t>(p.selected) + 1;
  if (ImGui::Button("+ step")) {
    RoutineItem it;
    it.name = "AS1";
    insert_routine_item(m, at, it);
  }
  ImGui::SameLine();
  if (ImGui::Button("+ gesture")) {
    RoutineItem it;
    it.kind = RoutineItem::Kind::gesture;
    it.name = "HA2";
    insert_routine_item(m, at, it);
  }
  ImGui::SameLine();
  if (ImGui::Button("+ jump")) {
    RoutineItem it;
    it.kind = RoutineItem::Kind::jump;
    it.name = "standing";
    insert_routine_item(m, at, it);
  }
  if (p.selected >= 0) {
    const size_t i = static_cast<size_t>(p.selected);
    ImGui::SameLine();
    if (ImGui::Button("Duplicate")) duplicate_routine_item(m, i);
    ImGui::SameLine();
    if (ImGui::Button("Delete")) {
      delete_routine_item(m, i);
    }
    ImGui::SameLine();
    if (ImGui::ArrowButton("up", ImGuiDir_Up) && i > 0 && move_routine_item(m, i, i - 1)) --p.selected;
    ImGui::SameLine();
    if (ImGui::ArrowButton("down", ImGuiDir_Down) && i + 1 < routine.size() && move_routine_item(m, i, i + 1)) ++p.selected;
  }
  if (p.selected >= 0 && p.selected < static_cast<int>(routine.size())) {
    RoutineItem it = routine[static_cast<size_t>(p.selected)];
    bool changed = false;
    if (it.kind == RoutineItem::Kind::action) {
      int kind = std::clamp(it.name.size() == 3 ? it.name[2] - '1' : 0, 0, 5);
      if (ImGui::Combo("action", &kind, kActions, 6)) {
        it.name = "AS" + std::to_string(kind + 1);
        changed = true;
      }
    } else if (it.kind == RoutineItem::Kind::gesture) {
      int g = std::clamp(it.name.size() == 3 ? it.name[2] - '1' : 0, 0, 4);
      if (ImGui::Combo("gesture", &g, kGestures, 5)) {
        it.name = kGestures[g];
        changed = true;
      }
    } else {
      int kind = it.name == "pole" ? 1 : 0;
      const char* kinds[] = {"standing", "pole"};
      if (ImGui::Combo("jump", &kind, kinds, 2)) {
        it.name = kinds[kind];
        changed = true;
      }
      changed |= ImGui::DragFloat("v0 m/s", &it.jump.v0, 0.02f, 0.5f, 12.0f, "%.2f");
      changed |= ImGui::Checkbox("high arc", &it.jump.high_arc);
    }
    if (it.kind != RoutineItem::Kind::gesture) {
      int poles[2] = {it.left_pole, it.right_pole};
      if (ImGui::InputInt2("left, right pole", poles, ImGuiInputTextFlags_EnterReturnsTrue)) {
        it.left_pole = poles[0];
        it.right_pole = poles[1];
        changed = true;
      }
    }
    float dur = static_cast<float>(it.beats);
    if (ImGui::DragFloat("length, beats (0: default)", &dur, 0.05f, 0.0f, 64.0f, "%.2f")) {
      it.beats = dur;
      changed = true;
    }
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    if (changed) {
      const std::string dropped = edits_dropped_by(m, [&] {
        auto r = routine;
        r[static_cast<size_t>(p.selected)] = it;
        return r;
      }());
      if (!set_routine_item(m, static_cast<size_t>(p.selected), it, p.merge) && !dropped.empty()) {
        m.status += " (would drop: " + dropped + ")";
      }
    }
  }
  ImGui::Separator();
  ImGui::TextUnformatted("Plan route from the routine's end to:");
  ImGui::InputInt2("goal left, right", p.goal);
  ImGui::DragFloat("max v0", &p.max_v0, 0.05f, 0.5f, 12.0f, "%.2f m/s");
  if (ImGui::Button("Plan route...")) {
    p.plan = plan_route_from_end(m, {p.goal[0], p.goal[1]}, p.max_v0);
    p.has_plan = true;
    if (!p.plan.feasible) m.status = "route: " + p.plan.error;
  }
  if (p.has_plan && p.plan.feasible) {
    ImGui::SameLine();
    if (ImGui::Button("Accept")) {
      if (append_route(m, p.plan)) p.has_plan = false;
    }
    ImGui::SameLine();
    if (ImGui::Button("Discard")) p.has_plan = false;
    for (size_t i = 0; p.has_plan && i < p.plan.moves.size(); ++i) {
      ImGui::Text("%s", item_label(p.plan.moves[i].item, i).c_str());
    }
    if (p.has_plan) ImGui::Text("%.2f s, %zu states expanded", p.plan.duration, p.plan.expanded);
  }
  ImGui::End();
}

}  // namespace meihua::ui
