#include "ui/panels_routine.h"

#include "ui/direct_state.h"
#include "ui/routine_commands.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace meihua::ui {
namespace {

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

void draw_routine_view_menu_items(EditorUi& ui) {
  ImGui::Separator();
  ImGui::MenuItem("Routine panel", nullptr, &ui.panels.routine_open);
  note_direct_rect(ui, "menu_routine_panel");
  ImGui::MenuItem("Stage panel", nullptr, &ui.panels.stage_open);
  note_direct_rect(ui, "menu_stage_panel");
  ImGui::MenuItem("Rhythm panel", nullptr, &ui.panels.rhythm_open);
  note_direct_rect(ui, "menu_rhythm_panel");
}

// The item's rhythm: what it came to (beats, seconds, the exaggeration used and any
// clamp), its own exaggeration and timing, and for a jump "Land on the beat". True when
// `it` was changed (the caller applies it as one edit with `merge`).
static bool draw_item_rhythm(EditorUi& ui, EditorModel& m, RoutineItem& it, size_t index, uint64_t& merge, float max_v0) {
  bool changed = false;
  const std::vector<ItemRhythm>& rhythm = item_rhythm(m);
  if (index < rhythm.size()) {
    const ItemRhythm& r = rhythm[index];
    ImGui::TextDisabled("%.2f beats, %.3f s (from %.3f s); exaggeration %.2f", r.beats, r.end - r.start, r.start, r.exaggerate);
    if (!r.clamp.empty()) {
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 190, 90, 255));
      ImGui::TextWrapped("clamped: %s", r.clamp.c_str());
      ImGui::PopStyleColor();
    }
  }
  const bool x_changed = ImGui::SliderFloat("exaggeration##item", &it.exaggerate, 0.0f, kMaxExaggeration, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemActivated()) merge = next_merge_id();
  note_direct_rect(ui, "item_exaggeration");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("This item's amplitude, times the whole routine's (Rhythm panel); ctrl+click to type");
  changed |= x_changed;
  if (ImGui::TreeNode("timing##item")) {
    auto drag = [&](const char* label, double* v, double lo, double hi, const char* help) {
      ImGui::SetNextItemWidth(90);
      changed |= ImGui::DragScalar(label, ImGuiDataType_Double, v, 0.01f, &lo, &hi, "%.2f", ImGuiSliderFlags_AlwaysClamp);
      if (ImGui::IsItemActivated()) merge = next_merge_id();
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", help);
    };
    ItemTiming& t = it.timing;
    drag("anticipation", &t.anticipation, 0.0, 8.0, "Weight of the anticipation; all four 0: the design's proportions");
    ImGui::SameLine();
    drag("action", &t.action, 0.0, 8.0, "Weight of the action, up to the accent");
    drag("reaction", &t.reaction, 0.0, 8.0, "Weight of the reaction, after the accent");
    ImGui::SameLine();
    drag("hold", &t.hold, 0.0, 8.0, "Weight of the still hold at the end");
    drag("accent beat", &t.accent, -1.0, 64.0, "Beats from the item's start where the accent falls (the contact, the landing); -1: where the phases put it");
    ImGui::SameLine();
    drag("swing", &t.swing, -kMaxSwing, kMaxSwing, "The accent late (> 0) or early (< 0) by this fraction of a beat");
    ImGui::TreePop();
  }
  if (it.kind == RoutineItem::Kind::jump) {
    if (ImGui::Button("Land on the beat")) land_on_beat(m, index, max_v0);
    note_direct_rect(ui, "land_on_beat");
    if (ImGui::IsItemHovered()) {
      ImGui::SetTooltip("Pick the V0 (either arc, up to the max v0 below: %.2f m/s) whose flight lands the feet on the next beat", max_v0);
    }
  }
  return changed;
}

void draw_routine_panel(EditorUi& ui) {
  draw_open_dialog(ui);
  if (!ui.panels.routine_open) return;
  EditorModel& m = *ui.model;
  RoutinePanelState& p = ui.panels.routine;
  DirectState& s = ui.panels.direct;
  s.prune(m.doc);
  // Over the curve editor (the right column above the timeline); the Stage panel goes under it.
  const Rect& c = ui.layout.curves;
  ImGui::SetNextWindowPos(ImVec2(c.x + 4, c.y + 4), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(std::max(300.0f, c.w - 8), std::max(240.0f, ui.layout.timeline.y - c.y - 8)), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Routine", &ui.panels.routine_open)) {
    ImGui::End();
    return;
  }
  auto& routine = m.doc.routine;
  // The first item that does not generate, recomputed when the document changes.
  ProblemCache& cache = ui.panels.routine_problem;
  const auto key = std::make_tuple(m.history.revision(), m.history.size(), &m.doc, routine.size(), m.doc.poles.size());
  if (key != cache.key) {
    cache.problem = current_problem(m);
    cache.key = key;
  }
  const ItemProblem& problem = cache.problem;
  ImGui::BeginChild("items", ImVec2(0, 120), true);
  for (size_t i = 0; i < routine.size(); ++i) {
    const int ii = static_cast<int>(i);
    // The first item that cannot be generated is red; the ones after it wait (no keys).
    const bool bad = problem.index == ii;
    const bool waiting = problem.index >= 0 && ii > problem.index;
    if (bad) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 80, 80, 255));
    if (waiting) ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(200, 130, 130, 255));
    const bool selected = s.has_items() && ii >= s.item_first && ii <= s.item_last;
    if (ImGui::Selectable(item_label(routine[i], i).c_str(), selected)) s.select_item(ii, ImGui::GetIO().KeyShift);
    note_direct_rect(ui, "item_" + std::to_string(i));
    if (bad && ImGui::IsItemHovered()) ImGui::SetTooltip("%s\n%s", problem.reason.c_str(), problem.fix.c_str());
    if (waiting && ImGui::IsItemHovered()) ImGui::SetTooltip("no keys until routine[%d] is fixed", problem.index);
    if (bad || waiting) ImGui::PopStyleColor();
    // Drag to reorder.
    if (ImGui::IsItemActive() && !ImGui::IsItemHovered()) {
      const float dy = ImGui::GetMouseDragDelta(0).y;
      const int to = ii + (dy < 0 ? -1 : 1);
      if (to >= 0 && to < static_cast<int>(routine.size()) && std::abs(dy) > ImGui::GetTextLineHeight()) {
        if (move_routine_item(m, i, static_cast<size_t>(to))) s.select_item(to, false);
        ImGui::ResetMouseDragDelta();
      }
    }
  }
  ImGui::EndChild();
  note_direct_rect(ui, "routine_items");  // the list's visible part (its items scroll inside)
  if (problem.index >= 0) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 90, 90, 255));
    ImGui::TextWrapped("%s", problem.reason.c_str());
    if (!problem.fix.empty()) ImGui::TextWrapped("fix: %s", problem.fix.c_str());
    ImGui::PopStyleColor();
  }
  const size_t at = s.has_items() ? static_cast<size_t>(s.item_last) + 1 : routine.size();
  auto insert = [&](RoutineItem it) {
    if (insert_routine_item(m, at, it)) s.select_item(static_cast<int>(at), false);
  };
  if (ImGui::Button("+ step")) {
    RoutineItem it;
    it.name = "AS1";
    insert(it);
  }
  note_direct_rect(ui, "add_step");
  ImGui::SameLine();
  if (ImGui::Button("+ gesture")) {
    RoutineItem it;
    it.kind = RoutineItem::Kind::gesture;
    it.name = "HA2";
    insert(it);
  }
  note_direct_rect(ui, "add_gesture");
  ImGui::SameLine();
  if (ImGui::Button("+ jump")) {
    RoutineItem it;
    it.kind = RoutineItem::Kind::jump;
    it.name = "standing";
    insert(it);
  }
  note_direct_rect(ui, "add_jump");
  if (s.has_items()) {
    const size_t i = static_cast<size_t>(s.item_first);
    ImGui::SameLine();
    if (ImGui::Button("Duplicate")) {
      if (duplicate_routine_item(m, i)) s.select_item(static_cast<int>(i) + 1, false);
    }
    ImGui::SameLine();
    if (ImGui::Button("Delete")) {
      // The selected items, last first (one undoable edit: the routine without them).
      std::vector<RoutineItem> r = routine;
      r.erase(r.begin() + s.item_first, r.begin() + s.item_last + 1);
      if (set_routine(m, std::move(r), "delete routine items")) s.select_item(std::min(s.item_first, static_cast<int>(routine.size()) - 1), false);
    }
    ImGui::SameLine();
    if (ImGui::ArrowButton("up", ImGuiDir_Up) && i > 0 && move_routine_item(m, i, i - 1)) s.select_item(static_cast<int>(i) - 1, false);
    ImGui::SameLine();
    if (ImGui::ArrowButton("down", ImGuiDir_Down) && i + 1 < routine.size() && move_routine_item(m, i, i + 1)) {
      s.select_item(static_cast<int>(i) + 1, false);
    }
  }
  if (s.has_items() && static_cast<size_t>(s.item_first) < routine.size()) {
    const size_t index = static_cast<size_t>(s.item_first);
    RoutineItem it = routine[index];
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
      if (ImGui::IsItemActivated()) p.merge = next_merge_id();
      changed |= ImGui::Checkbox("high arc", &it.jump.high_arc);
    }
    if (it.kind != RoutineItem::Kind::gesture) {
      int poles[2] = {it.left_pole, it.right_pole};
      ImGui::SetNextItemWidth(std::max(80.0f, ImGui::GetContentRegionAvail().x - 230.0f));
      if (ImGui::InputInt2("left, right pole", poles, ImGuiInputTextFlags_EnterReturnsTrue)) {
        it.left_pole = poles[0];
        it.right_pole = poles[1];
        changed = true;
      }
      ImGui::SameLine();
      if (ImGui::SmallButton("Pick in view")) start_pole_pick(m, s, PolePick::item_poles);
      note_direct_rect(ui, "pick_poles");
      if (ImGui::IsItemHovered()) ImGui::SetTooltip("Click the left foot's pole, then the right foot's, in the viewport");
    }
    // Said before a change: the item's own hand edits go with it (the others are kept).
    ItemEditsCache& edits_cache = ui.panels.item_edits;
    const auto edits_key = std::make_tuple(m.history.revision(), m.history.size(), &m.doc, index);
    if (edits_key != edits_cache.key) {
      edits_cache.edits = hand_edits_of_item(m, index);
      edits_cache.key = edits_key;
    }
    const std::vector<std::string>& item_edits = edits_cache.edits;
    if (!item_edits.empty()) {
      std::string list;
      for (const std::string& e : item_edits) list += (list.empty() ? "" : "; ") + e;
      ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 190, 90, 255));
      ImGui::TextWrapped("A change of this item drops its %zu hand edit%s: %s", item_edits.size(), item_edits.size() == 1 ? "" : "s",
                         list.c_str());
      ImGui::PopStyleColor();
    }
    float dur = static_cast<float>(it.beats);
    if (ImGui::DragFloat("length, beats", &dur, 0.05f, 0.0f, 64.0f, "%.2f")) {
      it.beats = dur;
      changed = true;
    }
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The item's length in beats of the tempo map; 0: the posers' default length");
    changed |= draw_item_rhythm(ui, m, it, index, p.merge, s.max_v0);
    if (changed) {
      const std::string dropped = edits_dropped_by(m, [&] {
        auto r = routine;
        r[index] = it;
        return r;
      }());
      if (!set_routine_item(m, index, it, p.merge) && !dropped.empty()) {
        m.status += " (would drop: " + dropped + ")";
      }
    }
  }
  ImGui::Separator();
  // Plan route: click the goal pole(s) in the viewport, see the plan over the pole tops.
  ImGui::Checkbox("replace the selected items", &s.plan_replace);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The plan starts where the first selected item starts and replaces the selected items; otherwise it is appended at the routine's end");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(120);
  ImGui::DragFloat("max v0", &s.max_v0, 0.05f, 0.5f, 12.0f, "%.2f m/s");
  if (ImGui::Button("Plan route...")) {
    discard_plan(s);
    start_pole_pick(m, s, PolePick::route_goal);
  }
  note_direct_rect(ui, "plan_route");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Click the goal poles in the viewport: the left foot's, then the right foot's (the same pole twice: both feet on it)");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(110);
  if (ImGui::InputInt2("goal", p.goal, ImGuiInputTextFlags_EnterReturnsTrue)) {
    s.goal = {p.goal[0], p.goal[1]};
    plan_to_goal(m, s);
  }
  if (s.has_plan && s.plan.feasible) {
    if (ImGui::Button(s.plan_first == s.plan_end ? "Accept (append)" : "Accept (replace)")) accept_plan(m, s);
    note_direct_rect(ui, "accept_plan_panel");
    ImGui::SameLine();
    if (ImGui::Button("Discard")) discard_plan(s);
    ImGui::SameLine();
    ImGui::Text("to %d, %d: %.2f s, %zu states expanded", s.goal.left, s.goal.right, s.plan.duration, s.plan.expanded);
    for (size_t i = 0; s.has_plan && i < s.plan.moves.size(); ++i) {
      ImGui::TextDisabled("%s", item_label(s.plan.moves[i].item, s.plan_first + i).c_str());
    }
  } else if (s.has_plan) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 90, 90, 255));
    ImGui::TextWrapped("no route: %s", message_of(s.plan.error).c_str());
    ImGui::PopStyleColor();
  }
  ImGui::End();
}

}  // namespace meihua::ui
