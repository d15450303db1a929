// The curve editor: value over time of the selected track with the Bezier handles of the
// active key's segments, presets, and numeric fields for exact values.
#include "ui/editor_ui.h"

#include "core/anim/transform.h"
#include "ui/curve_view.h"
#include "ui/sprites.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {


const char* kChannelNames[] = {"x", "y", "z", "yaw", "x y z"};
constexpr int kChannelAll = 4;  // ui.channel: x, y and z overlaid

ImU32 channel_color(TrackId track, int c) {
  if (is_swivel_track(track)) return IM_COL32(200, 140, 255, 255);
  static constexpr ImU32 kColors[] = {IM_COL32(240, 90, 90, 255), IM_COL32(120, 220, 110, 255), IM_COL32(100, 150, 255, 255),
                                      IM_COL32(230, 210, 90, 255)};
  return kColors[c];
}

void preset_buttons(EditorModel& m) {
  struct P {
    const char* label;
    EasePreset preset;
  };
  static constexpr P kPresets[] = {{"Hold", EasePreset::hold}, {"Linear", EasePreset::linear}, {"In", EasePreset::ease_in},
                                   {"Out", EasePreset::ease_out}, {"In-out", EasePreset::ease_in_out}};
  static constexpr const char* kTips[] = {"Hold: the value jumps at the next key (no easing)", "Linear: constant speed to the next key",
                                          "Ease in: start slowly, end fast", "Ease out: start fast, end slowly",
                                          "Ease in-out: slow at both keys"};
  int i = 0;
  for (const P& p : kPresets) {
    same_line_if_fits(ImGui::CalcTextSize(p.label).x + 2.0f * ImGui::GetStyle().FramePadding.x);
    if (ImGui::SmallButton(p.label)) apply_preset(m, p.preset);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s, for the segment after each selected key", kTips[i]);
    ++i;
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
  const bool swivel = is_swivel_track(track);

  // Track and channel pickers.
  ImGui::SetNextItemWidth(130);
  if (ImGui::BeginCombo("##track", std::string(track_name(track)).c_str())) {
    for (int ti = 0; ti < kTrackCount; ++ti) {
      const TrackId t = static_cast<TrackId>(ti);
      if (ImGui::Selectable(std::string(track_name(t)).c_str(), t == track)) m.selection.track = t;
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The track the curve editor shows and new keys (I) go on");
  // Auto: what moves most around the active key (else over the whole track).
  size_t first = 0, last = keys.size();
  if (m.selection.active && m.selection.active->track == track && m.selection.active->index >= 0) {
    const size_t i = static_cast<size_t>(m.selection.active->index);
    first = i > 0 ? i - 1 : 0;
    last = i + 1;
  }
  const int auto_c = auto_channel(keys, track, first, last);
  const int primary = swivel ? 0 : (ui.channel < 0 || ui.channel == kChannelAll ? auto_c : ui.channel);
  const ChannelMask mask = swivel ? channel_bit(0) : ui.channel == kChannelAll ? kChannelsXyz : channel_bit(primary);
  char channel_label[32];
  std::snprintf(channel_label, sizeof channel_label, "%s%s", swivel ? "angle" : kChannelNames[ui.channel == kChannelAll ? kChannelAll : primary],
                ui.channel < 0 && !swivel ? " (auto)" : "");
  same_line_if_fits(90);
  ImGui::SetNextItemWidth(90);
  if (ImGui::BeginCombo("##channel", channel_label)) {
    if (ImGui::Selectable("auto", ui.channel < 0)) ui.channel = -1;
    for (int c = 0; c <= kChannelAll && !swivel; ++c) {
      if (ImGui::Selectable(kChannelNames[c], ui.channel == c)) ui.channel = c;
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("The value channel plotted: auto (what moves most), x, y, z, yaw, or x y z overlaid");
  preset_buttons(m);
  same_line_if_fits(ImGui::CalcTextSize("All").x + 2.0f * ImGui::GetStyle().FramePadding.x);
  if (ImGui::SmallButton("All")) ui.curve_needs_frame = ui.curve_frame_all = true;
  ui.all_button = item_rect();
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Frame the whole track in the plot (Home over the plot)");

  const std::optional<KeyRef> active =
      m.selection.active && m.selection.active->track == track && m.selection.contains(*m.selection.active) ? m.selection.active : std::nullopt;
  if (active) key_fields(ui, *active);
  else ImGui::TextDisabled("Click a %s key to edit it; ctrl+click the curve to add one.", std::string(track_name(track)).c_str());

  // The view follows its subject (track, channels, active key); Home / All frame on request.
  if (ui.curve_needs_frame) {
    frame_curve_view(ui.curve, m, track, mask, ui.curve_frame_all);
    ui.curve_needs_frame = ui.curve_frame_all = false;
  } else {
    follow_curve_subject(ui.curve, m, track, mask);
  }

  // ---- the graph ----
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 o = ImGui::GetCursorScreenPos();
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 50.0f), std::max(ImGui::GetContentRegionAvail().y, 40.0f));
  const float left = o.x + 46.0f, right = o.x + size.x - 4.0f, top = o.y + 2.0f, bottom = o.y + size.y - 16.0f;
  const double t0 = ui.curve.t0, t1 = ui.curve.t1;
  const float v0 = ui.curve.v0, v1 = ui.curve.v1;
  auto X = [&](double t) { return left + static_cast<float>((t - t0) / (t1 - t0)) * (right - left); };
  auto Y = [&](double v) { return bottom - static_cast<float>((v - v0) / (v1 - v0)) * (bottom - top); };
  auto T_at = [&](float x) { return t0 + (x - left) / (right - left) * (t1 - t0); };
  auto V_at = [&](float y) { return v0 + (bottom - y) / (bottom - top) * (v1 - v0); };
  ui.curve_plot = {left, top, right - left, bottom - top};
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
  // The value curves, one sample every two pixel columns, one polyline per channel
  // (shared joints: about half the triangles of separate segments, which matters on
  // lavapipe, where the UI's triangles cost as much as its pixels). The track is
  // evaluated once per sample for every channel shown.
  const int samples = std::max(2, static_cast<int>(right - left) / 2);
  std::vector<ImVec2>& curve = ui.curve_points;
  std::vector<TrackValue>& values = ui.curve_values;
  values.clear();
  for (int i = 0; i <= samples; ++i) values.push_back(evaluate_track(keys, t0 + (t1 - t0) * i / samples, m.doc.g));
  for (int c = 0; c < kChannelCount; ++c) {
    if (!(mask & channel_bit(c))) continue;
    curve.clear();
    for (int i = 0; i <= samples; ++i) {
      curve.emplace_back(X(t0 + (t1 - t0) * i / samples), Y(channel_value(track, values[static_cast<size_t>(i)].position,
                                                                        values[static_cast<size_t>(i)].yaw, c)));
    }
    dl->AddPolyline(curve.data(), static_cast<int>(curve.size()), channel_color(track, c), ImDrawFlags_None, c == primary ? 2.0f : 1.5f);
  }
  // Keys, only those in the visible time range (binary search): a dot per channel shown.
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double pad_t = 8.0 / std::max(1.0f, right - left) * (t1 - t0);
  auto first_visible = std::lower_bound(keys.begin(), keys.end(), t0 - pad_t, [](const Key& k, double v) { return k.time < v; });
  struct PointHit {
    int index = -1;
    int channel = 0;
    float d2 = 50.0f;  // within ~7 px
  } point_hit;
  ui.active_point = {};
  for (int c = 0; c < kChannelCount; ++c) {
    if (!(mask & channel_bit(c))) continue;
    ImVec2 last_dot(-1e9f, -1e9f);
    for (auto it = first_visible; it != keys.end() && it->time <= t1 + pad_t; ++it) {
      const size_t i = static_cast<size_t>(it - keys.begin());
      const KeyRef ref{track, static_cast<int>(i)};
      const bool sel = m.selection.contains(ref);
      const ImVec2 at(X(it->time), Y(channel_value(track, it->position, it->yaw, c)));
      const float dx = mouse.x - at.x, dy = mouse.y - at.y;
      if (dx * dx + dy * dy < point_hit.d2) point_hit = {static_cast<int>(i), c, dx * dx + dy * dy};
      if (c == primary && m.selection.active && *m.selection.active == ref) ui.active_point = {at.x, at.y, 1.0f, 1.0f};
      // A dot within 2 px of the last one drawn is hidden under it: skip it (zoomed out on a
      // long routine that is most of them). Selected keys are always drawn.
      if (!sel && std::abs(at.x - last_dot.x) < 2.0f && std::abs(at.y - last_dot.y) < 2.0f) continue;
      last_dot = at;
      // A sprite (ui/sprites.h): one quad instead of ~20 anti-aliased triangles.
      draw_marker(dl, sel ? Marker::dot_selected : Marker::dot, at, sel ? IM_COL32(255, 255, 255, 255) : poser_color(it->poser));
    }
  }
  // Handles of the segments either side of the active key, on the primary channel.
  using HandleSpot = EditorUi::HandleSpot;
  std::vector<HandleSpot>& spots = ui.handle_spots;
  spots.clear();
  if (active) {
    const float px_per_s = (right - left) / static_cast<float>(t1 - t0);
    const float px_per_v = (bottom - top) / (v1 - v0);
    for (int seg = active->index - 1; seg <= active->index; ++seg) {
      if (seg < 0 || static_cast<size_t>(seg) + 1 >= keys.size()) continue;
      const Key& a = keys[static_cast<size_t>(seg)];
      const Key& b = keys[static_cast<size_t>(seg) + 1];
      if (a.interp != Interp::bezier) continue;
      const SegmentHandles h = segment_handles(a, b, track, primary, v1 - v0);
      const glm::vec2 units(1.0f / (px_per_s * static_cast<float>(b.time - a.time)), -1.0f / (px_per_v * h.value_scale));
      auto screen = [&](const glm::dvec2& p) { return ImVec2(X(p.x), Y(p.y)); };
      if (seg == active->index) spots.push_back({{track, seg}, 1, screen(h.anchor1), screen(h.handle1), units});
      // P2 hangs off the segment's end key.
      spots.push_back({{track, seg}, 2, screen(h.anchor2), screen(h.handle2), units});
    }
  }
  // The handle under the mouse (zoomed out, a handle can sit on its key).
  int spot = -1;
  float spot_d2 = 49.0f;
  for (size_t i = 0; i < spots.size(); ++i) {
    const float dx = mouse.x - spots[i].at.x, dy = mouse.y - spots[i].at.y;
    if (dx * dx + dy * dy < spot_d2) spot = static_cast<int>(i), spot_d2 = dx * dx + dy * dy;
  }
  // A handle within a few pixels of a key point is taken for the point: to grab it,
  // zoom in until it stands clear.
  if (point_hit.index >= 0 && std::sqrt(point_hit.d2) <= std::sqrt(spot_d2) + 3.0f) spot = -1;
  for (size_t i = 0; i < spots.size(); ++i) {
    const HandleSpot& s = spots[i];
    const bool hot = spot == static_cast<int>(i) ||
                     (ui.handle_dragging && ui.handle_drag.key == s.key && ui.handle_drag.handle == s.handle);
    dl->AddLine(s.anchor, s.at, IM_COL32(230, 230, 230, 200), 1.5f);
    dl->AddRectFilled(ImVec2(s.at.x - 4, s.at.y - 4), ImVec2(s.at.x + 4, s.at.y + 4),
                      hot ? IM_COL32(255, 200, 60, 255) : IM_COL32(240, 240, 240, 255));
  }
  // Preview range and playhead.
  if (m.view.has_range()) {
    const ImU32 shade = IM_COL32(0, 0, 0, 90);
    if (m.view.range_in > t0) dl->AddRectFilled(ImVec2(left, top), ImVec2(X(m.view.range_in), bottom), shade);
    if (m.view.range_out < t1) dl->AddRectFilled(ImVec2(X(m.view.range_out), top), ImVec2(right, bottom), shade);
  }
  const float px = X(m.view.playhead);
  dl->AddLine(ImVec2(px, top), ImVec2(px, bottom), IM_COL32(240, 70, 60, 200), 1.5f);
  ImGui::PopClipRect();
  if (keys.empty()) dl->AddText(ImVec2(left + 10, top + 10), IM_COL32(160, 160, 170, 255), "no keys on this track: press I or ctrl+click to insert one");

  // ---- input: drag a handle or a key point (shift locks the axis), ctrl+click adds a key,
  // the wheel zooms time, Home frames the track ----
  ImGui::SetCursorScreenPos(ImVec2(left, top));
  ImGui::InvisibleButton("##curve", ImVec2(right - left, bottom - top));
  const bool hovered = ImGui::IsItemHovered();
  ui.curve_plot_hovered = hovered;
  const ImGuiIO& io = ImGui::GetIO();
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ui.grab) {
    if (spot >= 0) {
      const HandleSpot& s = spots[static_cast<size_t>(spot)];
      if (begin_handle_drag(m, ui.handle_drag, s.key, s.handle)) {
        ui.handle_dragging = true;
        ui.handle_press = mouse;
        ui.handle_units = s.units;
      }
    } else if (point_hit.index >= 0 && !io.KeyCtrl) {
      const KeyRef ref{track, point_hit.index};
      if (io.KeyShift) m.selection.click(ref, true);
      else if (!m.selection.contains(ref)) m.selection.click(ref, false);
      m.selection.active = ref;
      if (m.selection.contains(ref) && begin_key_drag(m, ui.point_drag, m.ripple)) {
        const Key& k = keys[static_cast<size_t>(point_hit.index)];
        ui.point_dragging = true;
        ui.point_key = ref;
        ui.point_channel = point_hit.channel;
        ui.point_press = mouse;
        ui.point_position = k.position;
        ui.point_yaw = k.yaw;
        ui.point_moved = false;
      }
    } else if (io.KeyCtrl) {
      // ctrl+click on the plot: a new key at that time, with the clicked value.
      const double t = T_at(mouse.x);
      if (insert_key(m, track, t) && m.selection.active) {
        const KeyRef ref = *m.selection.active;
        const Key& k = m.doc.timeline.track(track).keys[static_cast<size_t>(ref.index)];
        glm::vec3 p = k.position;
        float yaw = k.yaw;
        const double v = V_at(mouse.y);
        if (swivel) p.x = static_cast<float>(v / kRadToDeg);
        else if (primary < 3) p[primary] = static_cast<float>(v);
        else yaw = static_cast<float>(v / kRadToDeg);
        set_key_value(m, ref, p, yaw);
      }
    }
  }
  if (ui.handle_dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      const glm::vec2 delta((mouse.x - ui.handle_press.x) * ui.handle_units.x, (mouse.y - ui.handle_press.y) * ui.handle_units.y);
      drag_handle(m, ui.handle_drag, delta, io.KeyShift);
    } else {
      ui.handle_dragging = false;
      end_drag(m);
    }
  }
  if (ui.point_dragging) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      float dx = mouse.x - ui.point_press.x, dy = mouse.y - ui.point_press.y;
      ui.point_moved |= std::abs(dx) >= 3.0f || std::abs(dy) >= 3.0f;
      if (io.KeyShift) (std::abs(dx) >= std::abs(dy) ? dy : dx) = 0.0f;  // axis lock
      if (ui.point_moved) {
        // Time: the keys retime as in the timeline (snapped to frames unless ctrl). Value:
        // the dragged key's channel, in the same undo entry.
        drag_keys(m, ui.point_drag, dx / (right - left) * (t1 - t0), io.KeyCtrl);
        const double dv = -dy / (bottom - top) * (v1 - v0);
        glm::vec3 p = ui.point_position;
        float yaw = ui.point_yaw;
        if (swivel) p.x += static_cast<float>(dv / kRadToDeg);
        else if (ui.point_channel < 3) p[ui.point_channel] += static_cast<float>(dv);
        else yaw += static_cast<float>(dv / kRadToDeg);
        set_key_value(m, ui.point_key, p, yaw, ui.point_drag.merge);
      }
    } else {
      ui.point_dragging = false;
      end_drag(m);
    }
  }
  if (hovered && point_hit.index >= 0 && !ui.point_dragging && !ui.handle_dragging) {
    const Key& k = keys[static_cast<size_t>(point_hit.index)];
    ImGui::SetTooltip("%s key %d, %s\nt = %.3f s (frame %.1f)   %s = %.3f\ndrag: time and value (shift: one axis, ctrl: no snapping)",
                      std::string(track_name(track)).c_str(), point_hit.index, std::string(poser_name(k.poser)).c_str(), k.time,
                      k.time * m.doc.fps, swivel ? "angle" : kChannelNames[point_hit.channel],
                      channel_value(track, k.position, k.yaw, point_hit.channel));
  }
  if (hovered && io.MouseWheel != 0.0f) {
    const double tm = T_at(mouse.x);
    const double f = std::pow(0.85, io.MouseWheel);
    ui.curve.t0 = tm - (tm - t0) * f;
    ui.curve.t1 = tm + (t1 - tm) * f;
  }
  if (hovered && ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Home))) ui.curve_needs_frame = ui.curve_frame_all = true;
  ImGui::End();
}

}  // namespace meihua::ui
