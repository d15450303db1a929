// The fixed tiling of the window and the panel helpers every panel uses: a fixed panel
// window, wrapping widgets, fitted text.
#include "ui/editor_ui.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace meihua::ui {
namespace {

constexpr ImGuiWindowFlags kPanelFlags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                                         ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoBackground;

}  // namespace

void place(const Rect& r) {
  ImGui::SetNextWindowPos(ImVec2(r.x, r.y));
  ImGui::SetNextWindowSize(ImVec2(r.w, r.h));
}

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

}  // namespace meihua::ui
