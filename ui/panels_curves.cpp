// The curve editor: value over time of the selected track with the Bezier handles of the
// active key's segments, presets, and numeric fields for exact values.
#include "ui/editor_ui.h"
#include "ui/sprites.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {

constexpr float kRadToDeg = 57.29577951308232f;

const char* kChannelNames[] = {"x", "y", "z", "yaw"};

float channel_value(const glm::vec3& p, float yaw, int c) { return c < 3 ? p[c] : yaw * kRadToDeg; }

// The channel with the widest range over the keys [first, last] (what moves the most).
int auto_channel(const std::vector<Key>& keys, TrackId track, size_t first, size_t last) {
  if (is_swivel_track(track)) return 0;
  int best = 1;
  float best_range = -1.0f;
  last = std::min(last, keys.empty() ? 0 : keys.size() - 1);
  for (int c = 0; c < 3; ++c) {
    float lo = 1e30f, hi = -1e30f;
    for (size_t i = first; i <= last && i < keys.size(); ++i) {
      const Key& k = keys[i];
      lo = std::min(lo, k.position[c]);
      hi = std::max(hi, k.position[c]);
    }
    if (hi - lo > best_range + 1e-4f) {
      best_range = hi - lo;
      best = c;
    }
  }
  return best;
}

void frame_curve(EditorUi& ui, const std::vector<Key>& keys, int channel, bool whole_track) {
  const EditorModel& m = *ui.model;
  double t0 = 0.0, t1 = std::max(m.duration(), 1.0);
  if (!whole_track && m.selection.active && m.selection.active->track == ui.curve_framed_track && m.selection.active->index >= 0 &&
             static_cast<size_t>(m.selection.active->index) < keys.size()) {
    // The active key with its neighbours: its two segments fill the view.
    const size_t i = static_cast<size_t>(m.selection.active->index);
    t0 = keys[i > 0 ? i - 1 : i].time;
    t1 = keys[std::min(i + 1, keys.size() - 1)].time;
    if (t1 - t0 < 0.2) t0 -= 0.1, t1 += 0.1;
  } else if (!keys.empty()) {
    t0 = keys.front().time;
    t1 = std::max(keys.back().time, t0 + 0.5);
  }
  const double pad = 0.04 * (t1 - t0);
  ui.curve_t0 = t0 - pad;
  ui.curve_t1 = t1 + pad;
  float lo = 1e30f, hi = -1e30f;
  // Sample the curve (flights and overshooting handles leave the key values' range).
  for (int i = 0; i <= 200; ++i) {
    const double t = ui.curve_t0 + (ui.curve_t1 - ui.curve_t0) * i / 200.0;
    const TrackValue v = evaluate_track(keys, t, m.doc.g);
    const float y = channel_value(v.position, v.yaw, channel);
    lo = std::min(lo, y);
    hi = std::max(hi, y);
  }
  if (keys.empty()) lo = 0.0f, hi = 1.0f;
  if (hi - lo < 0.05f) {
    const float mid = 0.5f * (lo + hi);
    lo = mid - 0.05f;
    hi = mid + 0.05f;
  }
  const float vpad = 0.12f * (hi - lo);
  ui.curve_v0 = lo - vpad;
  ui.curve_v1 = hi + vpad;
}

void preset_buttons(EditorModel& m) {
  struct P {
    const char* label;
    EasePreset preset;
  };
  static constexpr P kPresets[] = {{"Hold", EasePreset::hold}, {"Linear", EasePreset::linear}, {"In", EasePreset::ease_in},
                                   {"Out", EasePreset::ease_out}, {"In-out", EasePreset::ease_in_out}};
  for (const P& p : kPresets) {
    if (ImGui::SmallButton(p.label)) apply_preset(m, p.preset);
    ImGui::SameLine();
  }
}

// One undo entry per widget gesture: a fresh merge id when the widget activates.
uint64_t field_merge(EditorUi& ui) {
  if (ImGui::IsItemActivated() || ui.field_merge == 0) ui.field_merge = next_merge_id();
  return ui.field_merge;
}

void key_fields(EditorUi& ui, const KeyRef& ref) {
  EditorModel& m = *ui.model;
  const Key k = m.doc.timeline.track(ref.track).keys[static_cast<size_t>(ref.index)];
  ImGui::PushItemWidth(150);
  double t = k.time;
  if (ImGui::InputDouble("time s", &t, m.view.frame_duration(), 0.0, "%.4f", ImGuiInputTextFlags_EnterReturnsTrue)) {
    set_key_time(m, ref, t, true);
  }
  ImGui::SameLine();
  if (is_swivel_track(ref.track)) {
    float deg = k.position.x * kRadToDeg;
    const bool changed = ImGui::DragFloat("swivel deg", &deg, 0.5f, -180.0f, 180.0f, "%.1f");
    const uint64_t merge = field_merge(ui);
    if (changed) set_key_value(m, ref, {deg / kRadToDeg, 0.0f, 0.0f}, k.yaw, merge);
  } else {
    float yaw = k.yaw * kRadToDeg;
    const bool changed = ImGui::DragFloat("yaw deg", &yaw, 0.5f, -360.0f, 360.0f, "%.1f");
    const uint64_t merge = field_merge(ui);
    if (changed) set_key_value(m, ref, k.position, yaw / kRadToDeg, merge);
  }
  ImGui::PopItemWidth();
  if (!is_swivel_track(ref.track)) {
    ImGui::PushItemWidth(330);
    float p[3] = {k.position.x, k.position.y, k.position.z};
    const bool changed = ImGui::DragFloat3("position m", p, 0.005f, -50.0f, 50.0f, "%.3f");
    const uint64_t merge = field_merge(ui);
    if (changed) set_key_value(m, ref, {p[0], p[1], p[2]}, k.yaw, merge);
    ImGui::PopItemWidth();
  }
  if (k.interp == Interp::bezier) {
    ImGui::PushItemWidth(330);
    float e[4] = {k.ease.x1, k.ease.y1, k.ease.x2, k.ease.y2};
    const bool changed = ImGui::DragFloat4("ease x1 y1 x2 y2", e, 0.005f, -1.0f, 2.0f, "%.3f");
    const uint64_t merge = field_merge(ui);
    if (changed) set_ease(m, ref, {std::clamp(e[0], 0.0f, 1.0f), e[1], std::clamp(e[2], 0.0f, 1.0f), e[3]}, merge);
    ImGui::PopItemWidth();
  } else {
    ImGui::TextDisabled("%s segment: %s", std::string(interp_name(k.interp)).c_str(),
                        k.interp == Interp::ballistic ? "follows gravity (set V0 in the jump panel)" : "pick a preset to ease it");
  }
}

}  // namespace

void draw_curves(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!begin_panel("Curves", ui.layout.curves, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) return;
  const TrackId track = m.selection.track;
  const auto& keys = m.doc.timeline.track(track).keys;

  // Track and channel pickers.
  ImGui::PushItemWidth(130);
  if (ImGui::BeginCombo("##track", std::string(track_name(track)).c_str())) {
    for (int ti = 0; ti < kTrackCount; ++ti) {
      const TrackId t = static_cast<TrackId>(ti);
      if (ImGui::Selectable(std::string(track_name(t)).c_str(), t == track)) {
        m.selection.track = t;
        ui.curve_needs_frame = true;
      }
    }
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  // Auto: what moves most around the active key (else over the whole track).
  size_t first = 0, last = keys.size();
  if (m.selection.active && m.selection.active->track == track && m.selection.active->index >= 0) {
    const size_t i = static_cast<size_t>(m.selection.active->index);
    first = i > 0 ? i - 1 : 0;
    last = i + 1;
  }
  const int auto_c = auto_channel(keys, track, first, last);
  const int channel = is_swivel_track(track) ? 0 : (ui.channel < 0 ? auto_c : ui.channel);
  char channel_label[32];
  std::snprintf(channel_label, sizeof channel_label, "%s%s", is_swivel_track(track) ? "angle" : kChannelNames[channel],
                ui.channel < 0 ? " (auto)" : "");
  ImGui::PushItemWidth(90);
  if (ImGui::BeginCombo("##channel", channel_label)) {
    if (ImGui::Selectable("auto", ui.channel < 0)) ui.channel = -1, ui.curve_needs_frame = true;
    for (int c = 0; c < 4 && !is_swivel_track(track); ++c) {
      if (ImGui::Selectable(kChannelNames[c], ui.channel == c)) ui.channel = c, ui.curve_needs_frame = true;
    }
    ImGui::EndCombo();
  }
  ImGui::PopItemWidth();
  ImGui::PopItemWidth();
  ImGui::SameLine();
  preset_buttons(m);
  if (ImGui::SmallButton("All")) ui.curve_needs_frame = ui.curve_frame_all = true;

  const std::optional<KeyRef> active =
      m.selection.active && m.selection.active->track == track && m.selection.contains(*m.selection.active) ? m.selection.active : std::nullopt;
  if (active) key_fields(ui, *active);
  else ImGui::TextDisabled("Click a %s key in the timeline to edit it here.", std::string(track_name(track)).c_str());

  if (ui.curve_needs_frame || ui.curve_framed_track != track) {
    ui.curve_framed_track = track;
    frame_curve(ui, keys, channel, ui.curve_frame_all);
    ui.curve_needs_frame = false;
    ui.curve_frame_all = false;
  }

  // ---- the graph ----
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 o = ImGui::GetCursorScreenPos();
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 50.0f), std::max(ImGui::GetContentRegionAvail().y, 40.0f));
  const float left = o.x + 46.0f, right = o.x + size.x - 4.0f, top = o.y + 2.0f, bottom = o.y + size.y - 16.0f;
  const double t0 = ui.curve_t0, t1 = ui.curve_t1;
  const float v0 = ui.curve_v0, v1 = ui.curve_v1;
  auto X = [&](double t) { return left + static_cast<float>((t - t0) / (t1 - t0)) * (right - left); };
  auto Y = [&](float v) { return bottom - (v - v0) / (v1 - v0) * (bottom - top); };
  dl->AddRectFilled(ImVec2(left, top), ImVec2(right, bottom), IM_COL32(26, 28, 32, 255));
  // Grid with value labels.
  for (int i = 0; i <= 4; ++i) {
    const float v = v0 + (v1 - v0) * static_cast<float>(i) / 4.0f;
    const float y = Y(v);
    dl->AddLine(ImVec2(left, y), ImVec2(right, y), IM_COL32(55, 58, 66, 255));
    char label[24];
    std::snprintf(label, sizeof label, "%.2f", v);
    dl->AddText(ImVec2(o.x, y - 7), IM_COL32(150, 152, 160, 255), label);
  }
  for (int i = 0; i <= 6; ++i) {
    const double t = t0 + (t1 - t0) * i / 6.0;
    const float x = X(t);
    dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), IM_COL32(50, 53, 60, 255));
    char label[24];
    std::snprintf(label, sizeof label, "%.2fs", t);
    dl->AddText(ImVec2(x - 14, bottom + 1), IM_COL32(150, 152, 160, 255), label);
  }
  ImGui::PushClipRect(ImVec2(left, top), ImVec2(right, bottom), true);
  // Jump flights behind the curve.
  for (const JumpSpan& s : m.doc.timeline.jumps) {
    if (s.landing < t0 || s.takeoff > t1) continue;
    dl->AddRectFilled(ImVec2(X(s.takeoff), top), ImVec2(X(s.landing), bottom), IM_COL32(235, 160, 60, 28));
  }
  // The value curve, one sample a pixel column.
  const ImU32 curve_col = is_swivel_track(track) ? IM_COL32(200, 140, 255, 255)
                          : channel == 0         ? IM_COL32(240, 90, 90, 255)
                          : channel == 1         ? IM_COL32(120, 220, 110, 255)
                          : channel == 2         ? IM_COL32(100, 150, 255, 255)
                                                 : IM_COL32(230, 210, 90, 255);
  // One polyline (shared joints: about half the triangles of separate segments, which
  // matters on lavapipe, where the UI's triangles cost as much as its pixels).
  const int samples = std::max(2, static_cast<int>(right - left) / 2);
  std::vector<ImVec2>& curve = ui.curve_points;
  curve.clear();
  for (int i = 0; i <= samples; ++i) {
    const double t = t0 + (t1 - t0) * i / samples;
    const TrackValue v = evaluate_track(keys, t, m.doc.g);
    curve.emplace_back(X(t), Y(channel_value(v.position, v.yaw, channel)));
  }
  dl->AddPolyline(curve.data(), static_cast<int>(curve.size()), curve_col, ImDrawFlags_None, 2.0f);
  // Keys.
  auto value_of = [&](const Key& k) { return channel_value(k.position, k.yaw, channel); };
  ImVec2 last_dot(-1e9f, -1e9f);
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].time < t0 - 1.0 || keys[i].time > t1 + 1.0) continue;
    const KeyRef ref{track, static_cast<int>(i)};
    const bool sel = m.selection.contains(ref);
    const ImVec2 at(X(keys[i].time), Y(value_of(keys[i])));
    // A dot within 2 px of the last one drawn is hidden under it: skip it (zoomed out on a
    // long routine that is most of them). Selected keys are always drawn.
    if (!sel && std::abs(at.x - last_dot.x) < 2.0f && std::abs(at.y - last_dot.y) < 2.0f) continue;
    last_dot = at;
    // A sprite (ui/sprites.h): one quad instead of ~20 anti-aliased triangles.
    draw_marker(dl, sel ? Marker::dot_selected : Marker::dot, at, sel ? IM_COL32(255, 255, 255, 255) : poser_color(keys[i].poser));
  }
  // Handles of the segments either side of the active key.
  using HandleSpot = EditorUi::HandleSpot;
  std::vector<HandleSpot>& spots = ui.handle_spots;
  spots.clear();
  if (active) {
    for (int seg = active->index - 1; seg <= active->index; ++seg) {
      if (seg < 0 || static_cast<size_t>(seg) + 1 >= keys.size()) continue;
      const Key& a = keys[static_cast<size_t>(seg)];
      const Key& b = keys[static_cast<size_t>(seg) + 1];
      if (a.interp != Interp::bezier) continue;
      const double dt = b.time - a.time;
      float dv = value_of(b) - value_of(a);
      // A flat segment has no value scale; handles move in a quarter of the view instead.
      if (std::abs(dv) < 1e-4f) dv = 0.25f * (v1 - v0);
      const float px_per_s = (right - left) / static_cast<float>(t1 - t0);
      const float px_per_v = (bottom - top) / (v1 - v0);
      const glm::vec2 units(1.0f / (px_per_s * static_cast<float>(dt)), -1.0f / (px_per_v * dv));
      const ImVec2 A(X(a.time), Y(value_of(a))), B(X(b.time), Y(value_of(a) + dv));
      const ImVec2 B_real(X(b.time), Y(value_of(b)));
      auto point = [&](float hx, float hy) { return ImVec2(A.x + hx * (B.x - A.x), A.y + hy * (B.y - A.y)); };
      if (seg == active->index) spots.push_back({{track, seg}, 1, A, point(a.ease.x1, a.ease.y1), units});
      if (seg + 1 == active->index || seg == active->index) {
        ImVec2 p2 = point(a.ease.x2, a.ease.y2);
        // P2 hangs off the segment's end key.
        spots.push_back({{track, seg}, 2, B_real, p2, units});
      }
    }
  }
  std::optional<size_t> hovered_spot;
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  for (size_t i = 0; i < spots.size(); ++i) {
    const float dx = mouse.x - spots[i].at.x, dy = mouse.y - spots[i].at.y;
    if (dx * dx + dy * dy < 49.0f) hovered_spot = i;
  }
  for (size_t i = 0; i < spots.size(); ++i) {
    const HandleSpot& s = spots[i];
    const bool hot = (hovered_spot && *hovered_spot == i) ||
                     (ui.handle_dragging && ui.handle_drag.key == s.key && ui.handle_drag.handle == s.handle);
    dl->AddLine(s.anchor, s.at, IM_COL32(230, 230, 230, 200), 1.5f);
    dl->AddRectFilled(ImVec2(s.at.x - 4, s.at.y - 4), ImVec2(s.at.x + 4, s.at.y + 4),
                      hot ? IM_COL32(255, 200, 60, 255) : IM_COL32(240, 240, 240, 255));
  }
  // Playhead.
  const float px = X(m.view.playhead);
  dl->AddLine(ImVec2(px, top), ImVec2(px, bottom), IM_COL32(240, 70, 60, 200), 1.5f);
  ImGui::PopClipRect();
  if (keys.empty()) dl->AddText(ImVec2(left + 10, top + 10), IM_COL32(160, 160, 170, 255), "no keys on this track: press I to insert one");

  // ---- input: drag a handle (shift locks the axis); wheel zooms time; Home frames ----
  ImGui::SetCursorScreenPos(ImVec2(left, top));
  ImGui::InvisibleButton("##curve", ImVec2(right - left, bottom - top));
  const bool hovered = ImGui::IsItemHovered();
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && hovered_spot) {
    const HandleSpot& s = spots[*hovered_spot];
    if (begin_handle_drag(m, ui.handle_drag, s.key, s.handle)) {
      ui.handle_dragging = true;
      ui.handle_press = mouse;
      ui.handle_units = s.units;
    }
  }
  if (ui.handle_dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const glm::vec2 delta((mouse.x - ui.handle_press.x) * ui.handle_units.x, (mouse.y - ui.handle_press.y) * ui.handle_units.y);
      drag_handle(m, ui.handle_drag, delta, ImGui::GetIO().KeyShift);
    } else {
      ui.handle_dragging = false;
      end_drag(m);
    }
  }
  if (hovered && ImGui::GetIO().MouseWheel != 0.0f) {
    const double tm = t0 + (mouse.x - left) / (right - left) * (t1 - t0);
    const double f = std::pow(0.85, ImGui::GetIO().MouseWheel);
    ui.curve_t0 = tm - (tm - t0) * f;
    ui.curve_t1 = tm + (t1 - tm) * f;
  }
  if (hovered && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home))) ui.curve_needs_frame = ui.curve_frame_all = true;
  ImGui::End();
}

}  // namespace meihua::ui
