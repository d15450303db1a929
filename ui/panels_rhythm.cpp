// The Rhythm panel and the beat in the timeline.
#include "ui/editor_ui.h"
#include "ui/panels_routine.h"

#include "audio/tempo_fit.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace meihua::ui {
namespace {

// The timing every item shares, or the first item's when they differ (*same false).
ItemTiming shared_timing(const Performance& doc, bool* same) {
  *same = true;
  if (doc.routine.empty()) return {};
  for (const RoutineItem& i : doc.routine) *same = *same && i.timing == doc.routine.front().timing;
  return doc.routine.front().timing;
}

bool tip(const char* text) {
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", text);
  return true;
}

TempoSettings settings_or_default(const EditorModel& m) { return m.doc.tempo ? m.doc.tempo->settings() : TempoSettings{}; }

}  // namespace

bool beat_snapping(const EditorUi& ui, bool free) { return !free && ui.beat_snap != BeatSnap::off && ui.model->doc.tempo.has_value(); }

double beat_snapped(const EditorUi& ui, double t, bool free) {
  return beat_snapping(ui, free) ? snap_to_beat(ui.model->doc, t, ui.beat_snap) : t;
}

double beat_snapped_delta(const EditorUi& ui, const KeyDrag& drag, double delta, bool free) {
  if (!beat_snapping(ui, free)) return delta;
  for (size_t i = 0; i < drag.moving.size() && i < drag.original_times.size(); ++i) {
    if (drag.moving[i].track == drag.anchor.track && drag.moving[i].index == drag.anchor.index) {
      return snap_to_beat(ui.model->doc, drag.original_times[i] + delta, ui.beat_snap) - drag.original_times[i];
    }
  }
  return delta;
}

void tap_tempo(EditorUi& ui, double clock) {
  EditorModel& m = *ui.model;
  const bool placed = m.view.playing && std::abs(m.view.speed - 1.0) < 1e-9;
  const size_t before = ui.tap.count();
  ui.tap.tap(clock, placed ? std::optional<double>(m.view.playhead) : std::nullopt);
  if (ui.tap.count() <= before) ui.tap_merge = next_merge_id();  // a new run of taps: a new undo entry
  char line[160];
  const auto next = ui.tap.apply(settings_or_default(m));
  if (!next) {
    std::snprintf(line, sizeof line, "tap tempo: %zu tap%s, keep tapping on the beat (T)", ui.tap.count(), ui.tap.count() == 1 ? "" : "s");
    m.status = line;
    return;
  }
  if (set_tempo(m, next, ui.tap_merge)) {
    std::snprintf(line, sizeof line, "tap tempo: %.1f BPM from %zu taps%s", next->bpm, ui.tap.count(),
                  placed ? ", first beat on the first tap" : " (play to set the first beat too)");
    m.status = line;
  }
}

void draw_snap_selector(EditorUi& ui) {
  if (!ui.model->doc.tempo) return;
  char label[32];
  std::snprintf(label, sizeof label, "snap %s", beat_snap_name(ui.beat_snap));
  ImGui::SetNextItemWidth(96);
  if (ImGui::BeginCombo("##beatsnap", label)) {
    for (int i = 0; i < kBeatSnapCount; ++i) {
      const BeatSnap s = static_cast<BeatSnap>(i);
      if (ImGui::Selectable(beat_snap_name(s), s == ui.beat_snap)) ui.beat_snap = s;
    }
    ImGui::EndCombo();
  }
  tip("Keys and the playhead snap to beats or sub-beats of the tempo map (ctrl while dragging: no snapping)");
}

void draw_rhythm_rows(EditorUi& ui, ImDrawList* dl, float left, float right, float top, float bottom) {
  const EditorModel& m = *ui.model;
  const TimelineView& v = m.view;
  const float width = right - left;
  if (width <= 1.0f) return;
  const double t0 = v.time_at(0.0), t1 = v.time_at(width);
  auto X = [&](double t) { return left + static_cast<float>(v.x_of(t)); };
  // The waveform, faint, behind everything in the rows.
  if (ui.show_waveform && ui.audio.loaded() && t1 > t0) {
    const size_t columns = static_cast<size_t>(std::max(1.0f, std::floor(width / 2.0f)));
    const std::vector<audio::WaveformBucket> w = ui.audio.waveform.summary(t0, t1, columns);
    const float mid = 0.5f * (top + bottom), half = 0.5f * (bottom - top) * 0.95f;
    const float step = width / static_cast<float>(columns);
    for (size_t i = 0; i < w.size(); ++i) {
      const float lo = std::clamp(w[i].min, -1.0f, 1.0f), hi = std::clamp(w[i].max, -1.0f, 1.0f);
      if (hi - lo < 1e-3f) continue;
      const float x = left + step * static_cast<float>(i);
      dl->AddRectFilled(ImVec2(x, mid - hi * half), ImVec2(x + step, mid - lo * half), IM_COL32(110, 170, 230, 46));
    }
  }
  if (!m.doc.tempo) return;
  const TempoMap& tempo = *m.doc.tempo;
  // Beats closer than 5 px: bars only; sub-beats of the snap when they are 7 px apart.
  const double beat_px = v.pixels_per_second * 60.0 / tempo.bpm_at_time(0.5 * (t0 + t1));
  const int division = std::max(1, beat_snap_division(ui.beat_snap));
  const bool subs = division > 1 && beat_px / division >= 7.0;
  const bool beats = beat_px >= 5.0;
  const bool bar_labels = beat_px * tempo.settings().beats_per_bar >= 28.0;
  if (!beats && beat_px * tempo.settings().beats_per_bar < 4.0) return;  // even bars too dense to read
  const std::vector<GridLine> lines = tempo.grid(std::max(t0, -1e9), t1, subs ? division : 1, 20000);
  for (const GridLine& g : lines) {
    if (!g.bar && (!beats || (!g.whole && !subs))) continue;
    const float x = X(g.time);
    const ImU32 c = g.bar ? IM_COL32(235, 200, 120, 120) : g.whole ? IM_COL32(200, 200, 210, 52) : IM_COL32(200, 200, 210, 24);
    dl->AddLine(ImVec2(x, top), ImVec2(x, bottom), c, 1.0f);
    if (g.bar && bar_labels) {
      char label[24];
      std::snprintf(label, sizeof label, "%lld", static_cast<long long>(tempo.bar_beat(g.beat).bar));
      dl->AddText(ImVec2(x + 2, top + 1), IM_COL32(235, 200, 120, 170), label);
    }
  }
}

void draw_rhythm_panel(EditorUi& ui) {
  if (!ui.panels.rhythm_open) return;
  EditorModel& m = *ui.model;
  RhythmPanelState& p = ui.panels.rhythm;
  if (!p.synced || ui.audio.named != m.doc.audio) {
    std::snprintf(p.audio_path, sizeof p.audio_path, "%s", m.doc.audio.c_str());
    p.synced = true;
  }
  // Over the viewport's left side (the Routine panel takes the right column).
  const Rect& vp = ui.layout.viewport;
  ImGui::SetNextWindowPos(ImVec2(vp.x + 8, vp.y + 28), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(std::min(420.0f, vp.w - 16), std::min(420.0f, vp.h - 36)), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Rhythm", &ui.panels.rhythm_open)) {
    ImGui::End();
    return;
  }
  // ---- the tempo map ----
  bool has = m.doc.tempo.has_value();
  if (ImGui::Checkbox("Tempo map", &has)) set_tempo(m, has ? std::optional<TempoSettings>(settings_or_default(m)) : std::nullopt);
  tip("Give the routine a beat: bars and beats in the timeline, snapping, tap tempo (undoable)");
  if (m.doc.tempo) {
    TempoSettings s = m.doc.tempo->settings();
    double bpm = s.bpm, first = s.first_beat;
    int bpb = s.beats_per_bar;
    bool changed = false;
    ImGui::SetNextItemWidth(160);
    changed |= ImGui::DragScalar("BPM", ImGuiDataType_Double, &bpm, 0.1f, &kMinBpm, &kMaxBpm, "%.2f", ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    tip("The starting tempo, beats per minute (drag, or ctrl+click to type)");
    ImGui::SetNextItemWidth(160);
    const double lo = -60.0, hi = 60.0;
    changed |= ImGui::DragScalar("first beat, s", ImGuiDataType_Double, &first, 0.001f, &lo, &hi, "%.3f", ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    tip("When beat 1 of bar 1 falls (the offset of the drum's first beat)");
    ImGui::SetNextItemWidth(160);
    changed |= ImGui::SliderInt("beats a bar", &bpb, 1, kMaxBeatsPerBar, "%d", ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    if (changed) {
      s.bpm = bpm, s.first_beat = first, s.beats_per_bar = bpb;
      set_tempo(m, s, p.merge);
    }
    if (!s.changes.empty()) ImGui::TextDisabled("%zu tempo change%s later in the routine", s.changes.size(), s.changes.size() == 1 ? "" : "s");
    if (ImGui::Button("Tap (T)")) tap_tempo(ui, glfwGetTime());
    tip("Press on the beat a few times: the tempo follows from the second tap on; while playing at 1x the taps also place the bar lines");
    ImGui::SameLine();
    const auto tapped = ui.tap.bpm();
    if (tapped) ImGui::Text("%.1f BPM from %zu taps", *tapped, ui.tap.count());
    else ImGui::TextDisabled("%zu taps", ui.tap.count());
    ImGui::SameLine();
    draw_snap_selector(ui);
  }
  ImGui::Separator();
  // ---- exaggeration and timing of the whole routine ----
  float x = m.doc.exaggerate;
  ImGui::SetNextItemWidth(160);
  const bool x_changed = ImGui::SliderFloat("exaggeration", &x, 0.0f, kMaxExaggeration, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemActivated()) p.merge = next_merge_id();
  if (x_changed) set_exaggeration(m, x, p.merge);
  note_direct_rect(ui, "rhythm_exaggeration");
  tip("The whole routine's amplitude: 0 no crouch, lift, lean or head motion, 1 as designed, 2 twice (times each item's own; "
      "what the rig cannot reach is clamped and said). Ctrl+click to type");
  if (!m.doc.routine.empty()) {
    bool same = true;
    ItemTiming t = shared_timing(m.doc, &same);
    ImGui::TextDisabled(same ? "timing of every item" : "timing (the items differ: this is the first item's)");
    bool changed = false;
    auto weight = [&](const char* label, double* w, const char* help) {
      ImGui::SetNextItemWidth(70);
      const double lo = 0.0, hi = 8.0;
      changed |= ImGui::DragScalar(label, ImGuiDataType_Double, w, 0.01f, &lo, &hi, "%.2f", ImGuiSliderFlags_AlwaysClamp);
      if (ImGui::IsItemActivated()) p.merge = next_merge_id();
      tip(help);
    };
    weight("anticipation", &t.anticipation, "Weight of the anticipation (before the foot leaves, the push); all four 0: the design's proportions");
    ImGui::SameLine();
    weight("action", &t.action, "Weight of the action (up to the accent: the contact, the landing, the gesture's peak)");
    weight("reaction    ", &t.reaction, "Weight of the reaction (after the accent)");
    ImGui::SameLine();
    weight("hold", &t.hold, "Weight of the still hold at the end of each item");
    float swing = static_cast<float>(t.swing);
    ImGui::SetNextItemWidth(160);
    const bool swung = ImGui::SliderFloat("swing, beats", &swing, -static_cast<float>(kMaxSwing), static_cast<float>(kMaxSwing), "%.2f",
                                          ImGuiSliderFlags_AlwaysClamp);
    if (ImGui::IsItemActivated()) p.merge = next_merge_id();
    if (swung) {
      t.swing = swing;
      changed = true;
    }
    tip("Every accent late (> 0) or early (< 0) by this fraction of a beat");
    ImGui::SameLine();
    if (ImGui::SmallButton("Design timing")) {
      t = ItemTiming{};
      p.merge = 0;
      changed = true;
    }
    tip("Every item back to the design's phase proportions, no swing, the accent where the phases put it");
    if (changed) set_timing_of_all(m, t, p.merge);
  }
  ImGui::Separator();
  // ---- the drum ----
  ImGui::SetNextItemWidth(260);
  ImGui::InputText("##audio", p.audio_path, sizeof p.audio_path);
  tip("The drum recording (WAV, FLAC or OGG), relative to the performance file's folder or absolute");
  ImGui::SameLine();
  if (ImGui::Button("Load")) set_audio_path(m, p.audio_path);
  tip("Name this audio in the performance and load it (undoable)");
  if (!m.doc.audio.empty()) {
    ImGui::SameLine();
    if (ImGui::Button("Remove")) set_audio_path(m, "");
    tip("The performance names no audio any more (undoable)");
  }
  if (!ui.audio.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1.0f, 0.45f, 0.4f, 1.0f));
    ImGui::TextWrapped("%s", ui.audio.error.c_str());
    ImGui::PopStyleColor();
  } else if (ui.audio.loaded()) {
    const audio::DecodedAudio& a = *ui.audio.decoded;
    ImGui::Text("%s, %d Hz, %d channel%s, %.2f s", a.format.c_str(), a.sample_rate, a.channels, a.channels == 1 ? "" : "s", a.duration());
    ImGui::Text("sound: %s", ui.audio.playback && ui.audio.playback->audible() ? "on" : "none (no audio device): playing silently");
    ImGui::Checkbox("Waveform in the timeline", &ui.show_waveform);
    if (ui.audio.beats) {
      const audio::BeatResult& b = *ui.audio.beats;
      ImGui::Text("beats: %.2f BPM, first at %.3f s, confidence %.2f (%zu beats)", b.bpm, b.offset, b.confidence, b.beats.size());
      if (ImGui::Button("Use the drum's beats")) {
        const int bar = m.doc.tempo ? m.doc.tempo->settings().beats_per_bar : 4;
        if (set_tempo(m, audio::tempo_from_beats(b.beats, bar))) m.status = "tempo map fitted to the drum's beats";
      }
      tip("Set the tempo map from the detected beats: their tempo, the first beat, and tempo changes where the drum drifts");
      ImGui::SameLine();
      if (ImGui::Button("Fit the routine to the drum")) fit_to_drum(m, b.beats);
      note_direct_rect(ui, "fit_to_drum");
      tip("Retime the routine so that every foot contact and landing falls on a drum beat (the tempo map follows the drum; undoable)");
    } else if (!ui.audio.beats_error.empty()) {
      ImGui::TextDisabled("beats: %s", ui.audio.beats_error.c_str());
    }
  }
  ImGui::End();
}

}  // namespace meihua::ui
