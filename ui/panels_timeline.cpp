// The timeline panel: toolbar, ruler, jump spans and one row of key diamonds per track.
#include "ui/editor_ui.h"
#include "ui/sprites.h"

#include <algorithm>
#include <utility>
#include <cmath>
#include <cstdio>

namespace meihua::ui {
namespace {

constexpr float kDiamond = kDiamondHalf;  // half size, logical pixels (ui/sprites.h)

bool modifier_free() { return ImGui::GetIO().KeyCtrl; }  // ctrl: no snapping

// A tick step (seconds) that puts labels at least `min_px` apart.
double tick_step(double pixels_per_second, double fps, double min_px) {
  static constexpr double kSteps[] = {1.0 / 30, 1.0 / 15, 1.0 / 6, 0.25, 0.5, 1, 2, 5, 10, 20, 30, 60, 120, 300, 600};
  for (double s : kSteps) {
    if (s < 1.0 / fps - 1e-9) continue;
    if (s * pixels_per_second >= min_px) return s;
  }
  return 1200.0;
}

// Key under the mouse: nearest diamond within the row, or nullopt.
std::optional<KeyRef> hit_key(const EditorUi& ui, ImVec2 mouse) {
  const EditorModel& m = *ui.model;
  const TimelineGeometry& g = ui.timeline;
  const int row = static_cast<int>(std::floor((mouse.y - g.rows_y) / TimelineGeometry::kRowHeight)) - 1;
  if (row < 0 || row >= kTrackCount) return std::nullopt;
  const auto& keys = m.doc.timeline.tracks[static_cast<size_t>(row)].keys;
  const double t = m.view.time_at(mouse.x - g.keys_x);
  const double tolerance = (kDiamond + 2.0) / m.view.pixels_per_second;
  int best = -1;
  double best_d = tolerance;
  auto it = std::lower_bound(keys.begin(), keys.end(), t - tolerance, [](const Key& k, double v) { return k.time < v; });
  for (; it != keys.end() && it->time <= t + tolerance; ++it) {
    const double d = std::abs(it->time - t);
    if (d <= best_d) {
      best_d = d;
      best = static_cast<int>(it - keys.begin());
    }
  }
  if (best < 0) return std::nullopt;
  return KeyRef{static_cast<TrackId>(row), best};
}

bool tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
  return true;
}

void draw_toolbar(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const double duration = m.duration();
  if (ImGui::Button("|<")) m.view.scrub_to(m.view.play_start(), duration);
  tip("To the start (of the preview range when one is set)");
  ImGui::SameLine();
  if (ImGui::Button(m.view.playing ? "Pause" : "Play ", ImVec2(52, 0))) m.view.toggle_play(duration);
  tip("Play / pause (space)");
  ImGui::SameLine();
  if (ImGui::Button(">|")) m.view.scrub_to(m.view.play_end(duration), duration, true);
  tip("To the end (of the preview range when one is set)");
  ImGui::SameLine();
  ImGui::Checkbox("Loop", &m.view.loop);
  tip("Loop playback (of the preview range when one is set)");
  ImGui::SameLine();
  ImGui::Checkbox("Ripple", &m.ripple);
  tip("Ripple retime: moving keys moves every later key along");
  ImGui::SameLine();
  static constexpr double kSpeeds[] = {0.25, 0.5, 0.75, 1.0, 1.5, 2.0};
  char speed[32];
  std::snprintf(speed, sizeof speed, "%gx", m.view.speed);
  ImGui::SetNextItemWidth(58);
  if (ImGui::BeginCombo("##speed", speed)) {
    for (double s : kSpeeds) {
      std::snprintf(speed, sizeof speed, "%gx", s);
      if (ImGui::Selectable(speed, s == m.view.speed)) m.view.set_speed(s);
    }
    ImGui::EndCombo();
  }
  tip("Playback speed, 0.25x to 2x (, and . step it)");
  ImGui::SameLine();
  if (m.doc.tempo) {
    draw_snap_selector(ui);
    ImGui::SameLine();
  }
  if (ImGui::Button("[")) m.view.set_in(m.view.playhead, duration);
  tip("Preview range: the in point at the playhead ([ key)");
  ImGui::SameLine(0, 2);
  if (ImGui::Button("]")) m.view.set_out(m.view.playhead, duration);
  tip("Preview range: the out point at the playhead (] key)");
  if (m.view.has_range()) {
    ImGui::SameLine(0, 2);
    if (ImGui::Button("x")) m.view.clear_range();
    tip("Clear the preview range (\\ key): play everything");
  }
  // The buttons on the right; the readout gets what is left between (shortened to fit,
  // never covered). A window too narrow for both puts the buttons on a line of their own.
  static constexpr const char* kRight[] = {"Insert (I)", "Delete (X)", "Frame all", "Regenerate"};
  const ImGuiStyle& st = ImGui::GetStyle();
  float right_w = 0.0f;
  for (const char* b : kRight) right_w += ImGui::CalcTextSize(b).x + 2.0f * st.FramePadding.x + st.ItemSpacing.x;
  const float content_right = ImGui::GetWindowContentRegionMax().x;
  ImGui::SameLine();
  const float readout_x = ImGui::GetCursorPosX();
  char readout[128];
  std::snprintf(readout, sizeof readout, "frame %d  %.3f s / %.2f s  @ %g fps   keys %zu", m.view.frame(), m.view.playhead, duration,
                m.doc.fps, m.doc.timeline.key_count());
  float room = content_right - right_w - readout_x;
  if (room < 110.0f) {  // a second line: the readout, then the buttons
    ImGui::NewLine();
    room = content_right - right_w - ImGui::GetCursorPosX();
  }
  text_fitted(readout, room - st.ItemSpacing.x);
  ui.readout_rect = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
  ImGui::SameLine(content_right - right_w + st.ItemSpacing.x);
  if (ImGui::Button(kRight[0])) insert_key(m, m.selection.track, m.view.playhead, false);
  ui.insert_button = {ImGui::GetItemRectMin().x, ImGui::GetItemRectMin().y, ImGui::GetItemRectSize().x, ImGui::GetItemRectSize().y};
  tip("Insert a key on the selected track at the playhead (I)");
  ImGui::SameLine();
  if (ImGui::Button(kRight[1])) delete_selected(m);
  tip("Delete the selected keys (X or Delete)");
  ImGui::SameLine();
  if (ImGui::Button(kRight[2])) frame_all(ui);
  tip("Show the whole routine in the timeline (Home)");
  ImGui::SameLine();
  if (ImGui::Button(kRight[3])) {
    if (regenerate(m)) frame_all(ui);
  }
  tip("Rebuild every key from the routine (undoable)");
}

}  // namespace

ImU32 poser_color(Poser poser) {
  static const ImU32 kColors[kPoserCount] = {
      IM_COL32(96, 200, 255, 255),   // PF1 shift free foot
      IM_COL32(80, 150, 255, 255),   // PF2 lift foot
      IM_COL32(60, 110, 235, 255),   // PF3 place foot
      IM_COL32(255, 196, 70, 255),   // PT1 shift weight
      IM_COL32(255, 150, 60, 255),   // PT2 lower
      IM_COL32(255, 110, 80, 255),   // PT3 lift up
      IM_COL32(140, 230, 120, 255),  // PH1
      IM_COL32(100, 205, 140, 255),  // PH2
      IM_COL32(180, 230, 90, 255),   // PH3
      IM_COL32(80, 190, 180, 255),   // PH4
      IM_COL32(225, 225, 225, 255),  // manual
  };
  return kColors[static_cast<size_t>(poser)];
}

void frame_all(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const double width = ui.timeline.width > 10.0f ? ui.timeline.width : ui.layout.timeline.w - TimelineGeometry::kHeaderWidth - 16.0f;
  m.view.frame_range(0.0, std::max(m.duration(), 1.0), width);
  ui.curve_needs_frame = ui.curve_frame_all = true;
}

void draw_timeline(EditorUi& ui) {
  EditorModel& m = *ui.model;
  if (!begin_panel("Timeline", ui.layout.timeline, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse)) return;
  draw_toolbar(ui);

  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  TimelineGeometry& g = ui.timeline;
  g.keys_x = origin.x + TimelineGeometry::kHeaderWidth;
  g.ruler_y = origin.y;
  g.width = std::max(avail.x - TimelineGeometry::kHeaderWidth, 10.0f);
  const float area_right = g.keys_x + g.width;
  const float ruler_bottom = g.ruler_y + TimelineGeometry::kRulerHeight;
  const double duration = m.duration();
  const double t_left = m.view.time_at(0.0), t_right = m.view.time_at(g.width);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  auto X = [&](double t) { return g.keys_x + static_cast<float>(m.view.x_of(t)); };

  // ---- the ruler (stays put; the rows under it scroll when the panel is short) ----
  dl->AddRectFilled(ImVec2(origin.x, g.ruler_y), ImVec2(g.keys_x, ruler_bottom), IM_COL32(30, 32, 36, 255));
  dl->AddRectFilled(ImVec2(g.keys_x, g.ruler_y), ImVec2(area_right, ruler_bottom), IM_COL32(44, 47, 54, 255));
  dl->AddText(ImVec2(origin.x + 6, g.ruler_y + 4), IM_COL32(150, 150, 160, 255), "seconds / frames");
  ImGui::PushClipRect(ImVec2(g.keys_x, g.ruler_y), ImVec2(area_right, ruler_bottom), true);
  const double step = tick_step(m.view.pixels_per_second, m.doc.fps, 64.0);
  const double frame = m.view.frame_duration();
  if (frame * m.view.pixels_per_second >= 5.0) {
    const double f0 = std::floor(t_left / frame);
    for (double f = f0; f * frame <= t_right; f += 1.0) {
      const float x = X(f * frame);
      dl->AddLine(ImVec2(x, ruler_bottom - 4), ImVec2(x, ruler_bottom), IM_COL32(120, 124, 135, 255));
    }
  }
  for (double t = std::floor(t_left / step) * step; t <= t_right; t += step) {
    const float x = X(t);
    dl->AddLine(ImVec2(x, g.ruler_y + 12), ImVec2(x, ruler_bottom), IM_COL32(70, 74, 84, 255));
    char label[48];
    std::snprintf(label, sizeof label, "%.*fs  %d", step < 1.0 ? 2 : 0, t, static_cast<int>(std::lround(t * m.doc.fps)));
    dl->AddText(ImVec2(x + 3, g.ruler_y + 1), IM_COL32(200, 202, 210, 255), label);
  }
  // The preview range on the ruler.
  if (m.view.has_range()) {
    dl->AddRectFilled(ImVec2(X(m.view.range_in), ruler_bottom - 5), ImVec2(X(m.view.range_out), ruler_bottom), IM_COL32(240, 170, 60, 200));
  }
  const float px = X(m.view.playhead);
  dl->AddTriangleFilled(ImVec2(px - 6, g.ruler_y), ImVec2(px + 6, g.ruler_y), ImVec2(px, g.ruler_y + 8), IM_COL32(240, 70, 60, 255));
  dl->AddLine(ImVec2(px, g.ruler_y), ImVec2(px, ruler_bottom), IM_COL32(240, 70, 60, 255), 2.0f);
  ImGui::PopClipRect();
  // Ruler: press and drag scrubs the playhead.
  ImGui::SetCursorScreenPos(ImVec2(g.keys_x, g.ruler_y));
  ImGui::InvisibleButton("##ruler", ImVec2(g.width, TimelineGeometry::kRulerHeight));
  if (ImGui::IsItemActive()) {
    m.view.playing = false;
    const bool free = modifier_free();
    if (beat_snapping(ui, free)) m.view.scrub_to(beat_snapped(ui, m.view.time_at(mouse.x - g.keys_x), free), duration, true);
    else m.view.scrub_to(m.view.time_at(mouse.x - g.keys_x), duration, free);
  }

  // ---- the rows: a child window, so a short panel scrolls them (a scrollbar) ----
  ImGui::SetCursorScreenPos(ImVec2(origin.x, ruler_bottom));
  const float rows_h = TimelineGeometry::kRowHeight * (1 + kTrackCount);
  const float child_h = std::max(avail.y - TimelineGeometry::kRulerHeight, TimelineGeometry::kRowHeight);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::BeginChild("##rows", ImVec2(avail.x, child_h), false,
                    ImGuiWindowFlags_NoScrollWithMouse | ImGuiWindowFlags_NoBackground | ImGuiWindowFlags_AlwaysUseWindowPadding);
  ImGui::PopStyleVar();
  ui.rows_scroll_max = ImGui::GetScrollMaxY();
  ui.rows_visible = {origin.x, ruler_bottom, avail.x, child_h};
  dl = ImGui::GetWindowDrawList();
  g.rows_y = ImGui::GetCursorScreenPos().y;
  const float rows_bottom = g.rows_y + rows_h;
  // Backgrounds: alternating rows, the part past the end. Each pixel is covered once
  // (lavapipe blends every UI pixel: overdraw costs).
  for (int row = 0; row <= kTrackCount; ++row) {
    const float y = g.row_y(row);
    const bool selected_track = row >= 1 && static_cast<TrackId>(row - 1) == m.selection.track;
    // Odd rows show the window's own background (the swapchain's clear colour): half the
    // row pixels to blend.
    if (!selected_track && row % 2) continue;
    const ImU32 bg = selected_track ? IM_COL32(52, 58, 74, 255) : IM_COL32(40, 42, 48, 255);
    dl->AddRectFilled(ImVec2(origin.x, y), ImVec2(area_right, y + TimelineGeometry::kRowHeight), bg);
  }
  const float end_x = X(duration);
  if (end_x < area_right) dl->AddRectFilled(ImVec2(std::max(end_x, g.keys_x), g.rows_y), ImVec2(area_right, rows_bottom), IM_COL32(0, 0, 0, 60));
  // The beat (bar and beat lines) and the drum's waveform, behind the keys.
  ImGui::PushClipRect(ImVec2(g.keys_x, g.rows_y), ImVec2(area_right, rows_bottom), true);
  draw_rhythm_rows(ui, dl, g.keys_x, area_right, g.rows_y, rows_bottom);
  ImGui::PopClipRect();

  // Track names (click selects the track new keys go on).
  ImGui::PushClipRect(ImVec2(origin.x, g.rows_y), ImVec2(g.keys_x, rows_bottom), true);
  dl->AddText(ImVec2(origin.x + 6, g.row_y(0) + 2), IM_COL32(230, 190, 120, 255), "jumps");
  for (int ti = 0; ti < kTrackCount; ++ti) {
    const TrackId t = static_cast<TrackId>(ti);
    const bool sel = t == m.selection.track;
    dl->AddText(ImVec2(origin.x + 6, g.row_y(1 + ti) + 2), sel ? IM_COL32(255, 255, 255, 255) : IM_COL32(190, 192, 200, 255),
                std::string(track_name(t)).c_str());
  }
  ImGui::PopClipRect();
  ImGui::SetCursorScreenPos(ImVec2(origin.x, g.rows_y + TimelineGeometry::kRowHeight));
  ImGui::InvisibleButton("##tracknames", ImVec2(TimelineGeometry::kHeaderWidth, TimelineGeometry::kRowHeight * kTrackCount));
  if (ImGui::IsItemClicked(0)) {
    const int ti = static_cast<int>((mouse.y - g.row_y(1)) / TimelineGeometry::kRowHeight);
    if (ti >= 0 && ti < kTrackCount) m.selection.track = static_cast<TrackId>(ti);
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Click a track to show it in the curve editor and insert keys on it");

  ImGui::PushClipRect(ImVec2(g.keys_x, g.rows_y), ImVec2(area_right, rows_bottom), true);
  // Second grid lines through the rows.
  for (double t = std::floor(t_left / step) * step; t <= t_right; t += step) {
    const float x = X(t);
    dl->AddLine(ImVec2(x, g.rows_y), ImVec2(x, rows_bottom), IM_COL32(70, 74, 84, 255));
  }
  // Jump spans: anticipate / action (flight) / reaction.
  for (size_t j = 0; j < m.doc.timeline.jumps.size(); ++j) {
    const JumpSpan& s = m.doc.timeline.jumps[j];
    if (s.recover_end < t_left || s.anticipate_start > t_right) continue;
    const float y0 = g.row_y(0) + 3, y1 = g.row_y(1) - 3;
    const bool reachable = j < m.jumps.size() && m.jumps[j].reachable;
    dl->AddRectFilled(ImVec2(X(s.anticipate_start), y0), ImVec2(X(s.takeoff), y1), IM_COL32(90, 130, 200, 255));
    dl->AddRectFilled(ImVec2(X(s.takeoff), y0), ImVec2(X(s.landing), y1), reachable ? IM_COL32(235, 160, 60, 255) : IM_COL32(220, 60, 50, 255));
    dl->AddRectFilled(ImVec2(X(s.landing), y0), ImVec2(X(s.recover_end), y1), IM_COL32(90, 180, 120, 255));
    if (static_cast<int>(j) == m.selection.jump) {
      dl->AddRect(ImVec2(X(s.anticipate_start) - 1, y0 - 2), ImVec2(X(s.recover_end) + 1, y1 + 2), IM_COL32(255, 255, 255, 255), 0, 0, 2.0f);
    }
    char label[64];
    std::snprintf(label, sizeof label, "%d>%d %.2fs", s.from_pole, s.to_pole, s.landing - s.takeoff);
    if (X(s.landing) - X(s.takeoff) > 60) dl->AddText(ImVec2(X(s.takeoff) + 3, y0 - 1), IM_COL32(20, 20, 20, 255), label);
  }

  // Keys: only the ones inside the visible time range (binary search) of the rows that
  // are scrolled into view.
  std::optional<KeyRef> hovered;
  const bool area_hovered = ImGui::IsWindowHovered() && mouse.x >= g.keys_x && mouse.x < area_right &&
                            mouse.y >= g.rows_y && mouse.y < rows_bottom;
  if (area_hovered && ui.gesture == TimelineGesture::none) hovered = hit_key(ui, mouse);
  const double pad = (kDiamond + 1.0) / m.view.pixels_per_second;
  const float clip_top = ui.rows_visible.y, clip_bottom = ui.rows_visible.y + ui.rows_visible.h;
  for (int ti = 0; ti < kTrackCount; ++ti) {
    const TrackId t = static_cast<TrackId>(ti);
    const auto& keys = m.doc.timeline.tracks[static_cast<size_t>(ti)].keys;
    const float y = g.track_y(t);
    if (y + TimelineGeometry::kRowHeight < clip_top || y - TimelineGeometry::kRowHeight > clip_bottom) continue;
    auto it = std::lower_bound(keys.begin(), keys.end(), t_left - pad, [](const Key& k, double v) { return k.time < v; });
    auto key_x = [&](const Key& k) { return X(k.time); };
    // Segment lines between keys show the interpolation (hold thick grey, flight orange);
    // a run of segments of one kind is one line (far fewer triangles), up to the key after
    // the last visible one.
    auto segment_style = [](Interp interp) {
      return interp == Interp::ballistic ? std::pair{IM_COL32(235, 160, 60, 160), 1.0f}
             : interp == Interp::hold    ? std::pair{IM_COL32(120, 120, 130, 120), 3.0f}
                                         : std::pair{IM_COL32(150, 160, 190, 90), 1.0f};
    };
    if (it != keys.begin()) --it;  // the segment coming in from the left edge
    for (auto s = it; s != keys.end() && s + 1 != keys.end() && s->time <= t_right + pad;) {
      auto e = s + 1;
      while (e + 1 != keys.end() && e->interp == s->interp && e->time <= t_right + pad) ++e;
      const auto [color, thickness] = segment_style(s->interp);
      dl->AddLine(ImVec2(std::max(key_x(*s), g.keys_x - 10), y), ImVec2(std::min(key_x(*e), area_right + 10), y), color, thickness);
      s = e;
    }
    float last_x = -1e9f;
    for (; it != keys.end() && it->time <= t_right + pad; ++it) {
      const int index = static_cast<int>(it - keys.begin());
      const float x = key_x(*it);
      if (x < g.keys_x - kDiamond - 1) continue;
      const KeyRef ref{t, index};
      const bool sel = !m.selection.keys.empty() && m.selection.contains(ref);
      // Keys within 4 px of the last one drawn are all but hidden under it (a diamond is
      // 2 * kDiamond wide): drawn once, so ten thousand keys zoomed out stay cheap.
      // Selected keys are always drawn.
      if (!sel && x - last_x < 4.0f) continue;
      last_x = x;
      // A sprite (ui/sprites.h): one quad with its outline, instead of 10 triangles.
      if (sel) draw_marker(dl, Marker::diamond_selected, ImVec2(x, y), IM_COL32(255, 255, 255, 255));
      else draw_marker(dl, Marker::diamond, ImVec2(x, y), poser_color(it->poser));
    }
  }

  // Preview range: what is outside it is shaded.
  if (m.view.has_range()) {
    const ImU32 shade = IM_COL32(0, 0, 0, 80);
    if (X(m.view.range_in) > g.keys_x) dl->AddRectFilled(ImVec2(g.keys_x, g.rows_y), ImVec2(X(m.view.range_in), rows_bottom), shade);
    if (X(m.view.range_out) < area_right) dl->AddRectFilled(ImVec2(X(m.view.range_out), g.rows_y), ImVec2(area_right, rows_bottom), shade);
  }
  // Playhead.
  dl->AddLine(ImVec2(px, g.rows_y), ImVec2(px, rows_bottom), IM_COL32(240, 70, 60, 255), 2.0f);

  // Box selection rectangle.
  if (ui.gesture == TimelineGesture::box) {
    dl->AddRectFilled(ui.press, mouse, IM_COL32(120, 160, 255, 40));
    dl->AddRect(ui.press, mouse, IM_COL32(120, 160, 255, 200));
  }
  ImGui::PopClipRect();

  // ---- input ----
  // Key area.
  ImGui::SetCursorScreenPos(ImVec2(g.keys_x, g.rows_y));
  ImGui::InvisibleButton("##keys", ImVec2(g.width, rows_bottom - g.rows_y),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonMiddle);
  const bool keys_hovered = ImGui::IsItemHovered();
  const bool shift = ImGui::GetIO().KeyShift;
  if (keys_hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left) && !ui.grab) {
    ui.press = mouse;
    if (auto k = hit_key(ui, mouse)) {
      if (shift) {
        m.selection.click(*k, true);
        ui.gesture = m.selection.contains(*k) ? TimelineGesture::pending_keys : TimelineGesture::none;
      } else {
        if (!m.selection.contains(*k)) m.selection.click(*k, false);
        m.selection.active = *k;
        m.selection.track = k->track;
        ui.gesture = TimelineGesture::pending_keys;
      }
    } else if (mouse.y < g.row_y(1)) {
      // The jumps row: pick the span under the mouse.
      const double t = m.view.time_at(mouse.x - g.keys_x);
      for (size_t j = 0; j < m.doc.timeline.jumps.size(); ++j) {
        const JumpSpan& s = m.doc.timeline.jumps[j];
        if (t >= s.anticipate_start && t <= s.recover_end) m.selection.jump = static_cast<int>(j);
      }
      ui.gesture = TimelineGesture::none;
    } else {
      ui.gesture = TimelineGesture::box;
    }
  }
  if (keys_hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Middle)) {
    ui.gesture = TimelineGesture::pan;
    ui.press = mouse;
  }
  if (ui.gesture == TimelineGesture::pending_keys && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 3.0f)) {
    if (begin_key_drag(m, ui.key_drag, m.ripple)) ui.gesture = TimelineGesture::keys;
    else ui.gesture = TimelineGesture::none;
  }
  if (ui.gesture == TimelineGesture::keys) {
    const bool free = modifier_free();
    const double delta = (mouse.x - ui.press.x) / m.view.pixels_per_second;
    drag_keys(m, ui.key_drag, beat_snapped_delta(ui, ui.key_drag, delta, free), free || beat_snapping(ui, free));
  }
  if (ui.gesture == TimelineGesture::pan) {
    m.view.pan_pixels(-(mouse.x - ui.press.x));
    ui.press = mouse;
    if (!ImGui::IsMouseDown(ImGuiMouseButton_Middle)) ui.gesture = TimelineGesture::none;
  }
  if (ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    if (ui.gesture == TimelineGesture::keys) end_drag(m);
    if (ui.gesture == TimelineGesture::pending_keys && !shift) {
      // A click without a drag on a key of a multi-selection selects just that key.
      if (auto k = hit_key(ui, mouse)) m.selection.click(*k, false);
    }
    if (ui.gesture == TimelineGesture::box) {
      const float dx = std::abs(mouse.x - ui.press.x), dy = std::abs(mouse.y - ui.press.y);
      if (dx < 3 && dy < 3) {
        if (!shift) m.selection.clear();
      } else {
        const double t0 = m.view.time_at(std::min(mouse.x, ui.press.x) - g.keys_x);
        const double t1 = m.view.time_at(std::max(mouse.x, ui.press.x) - g.keys_x);
        auto row_of = [&](float y) {
          return std::clamp(static_cast<int>(std::floor((y - g.rows_y) / TimelineGeometry::kRowHeight)) - 1, 0, kTrackCount - 1);
        };
        m.selection.box(m.doc, t0, t1, static_cast<TrackId>(row_of(std::min(mouse.y, ui.press.y))),
                        static_cast<TrackId>(row_of(std::max(mouse.y, ui.press.y))), shift);
      }
    }
    if (ui.gesture != TimelineGesture::pan) ui.gesture = TimelineGesture::none;
  }
  // Hover: the key's poser, track and time.
  if (hovered && ui.gesture == TimelineGesture::none) {
    const Key& k = m.doc.timeline.track(hovered->track).keys[static_cast<size_t>(hovered->index)];
    ImGui::BeginTooltip();
    ImGui::TextColored(ImColor(poser_color(k.poser)), "%s", std::string(poser_name(k.poser)).c_str());
    ImGui::Text("%s key %d", std::string(track_name(hovered->track)).c_str(), hovered->index);
    ImGui::Text("t = %.3f s (frame %.1f)", k.time, k.time * m.doc.fps);
    ImGui::Text("%s", std::string(interp_name(k.interp)).c_str());
    if (k.pole >= 0) ImGui::Text("on pole %d", k.pole);
    ImGui::EndTooltip();
  }
  ImGui::EndChild();
  // Wheel: zoom about the mouse; shift+wheel pans.
  if (ImGui::IsWindowHovered(ImGuiHoveredFlags_ChildWindows) && ImGui::GetIO().MouseWheel != 0.0f && mouse.x >= g.keys_x) {
    const float wheel = ImGui::GetIO().MouseWheel;
    if (shift) m.view.pan_pixels(-wheel * 60.0);
    else m.view.zoom_about(mouse.x - g.keys_x, std::pow(1.2, wheel));
  }
  ImGui::End();
}

}  // namespace meihua::ui
