// The jump panel: where the selected jump flies, or why it cannot, and its V0, arc and g.
#include "ui/editor_ui.h"

#include "core/anim/transform.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {


}  // namespace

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

}  // namespace meihua::ui
