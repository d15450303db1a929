// The window tests' hooks: with --print-geometry, where the panels, items, keys and handles
// are on screen and the editor's state, as "geometry ..." lines on stdout.
#include "ui/editor_window.h"

#include "ui/panels_routine.h"

#include <cstdio>

namespace meihua::ui {

void print_geometry(EditorUi& ui, const EditorModel& model, float ui_scale) {
  std::string& last = ui.panels.last_geometry;
  char line[512];
  const TimelineGeometry& g = ui.timeline;
  std::string text;
  // Window pixels (logical units times the UI scale), as xdotool moves the mouse.
  const float k = ui_scale;
  std::snprintf(line, sizeof line, "geometry timeline keys_x %.3f rows_y %.3f row_h %.3f ruler_y %.3f ruler_h %.3f start %.9f pps %.9f fps %.9g\n",
                g.keys_x * k, g.rows_y * k, TimelineGeometry::kRowHeight * k, g.ruler_y * k, TimelineGeometry::kRulerHeight * k,
                model.view.start, model.view.pixels_per_second * k, model.doc.fps);
  text += line;
  std::snprintf(line, sizeof line, "geometry playhead frame %d time %.9f\n", model.view.frame(), model.view.playhead);
  text += line;
  // Panels and items as laid out this frame (window tests check that nothing is cut off
  // or covered): x0 y0 x1 y1 in window pixels.
  auto rect = [&](const char* name, const Rect& r) {
    std::snprintf(line, sizeof line, "geometry rect %s %.1f %.1f %.1f %.1f\n", name, r.x * k, r.y * k, (r.x + r.w) * k, (r.y + r.h) * k);
    text += line;
  };
  rect("viewport", ui.layout.viewport);
  rect("curves", ui.layout.curves);
  rect("jump", ui.layout.jump);
  rect("timeline", ui.layout.timeline);
  rect("status", ui.layout.status);
  rect("curve_plot", ui.curve_plot);
  rect("insert_button", ui.insert_button);
  rect("readout", ui.readout_rect);
  rect("jump_text", ui.jump_text);
  rect("status_message", ui.status_message);
  rect("status_frame_time", ui.status_frame_time);
  rect("rows_visible", ui.rows_visible);
  rect("all_button", ui.all_button);
  rect("active_point", ui.active_point);
  rect("v0_slider", ui.v0_slider);
  for (const auto& [name, r] : ui.menu_labels) rect(("menu_" + name).c_str(), r);
  std::snprintf(line, sizeof line, "geometry state keys %zu range %.6f %.6f speed %g keys_overlay %d onion %d trails %d\n",
                model.doc.timeline.key_count(), model.view.has_range() ? model.view.range_in : -1.0,
                model.view.has_range() ? model.view.range_out : -1.0, model.view.speed, ui.show_keys ? 1 : 0, ui.onion_skin ? 1 : 0,
                ui.motion_trails ? 1 : 0);
  text += line;
  std::snprintf(line, sizeof line,
                "geometry rhythm bpm %.3f first_beat %.4f audio %d beats %.3f taps %zu snap %s exaggerate %.3f tempo_changes %zu sound %d\n",
                model.doc.tempo ? model.doc.tempo->settings().bpm : 0.0, model.doc.tempo ? model.doc.tempo->settings().first_beat : 0.0,
                ui.audio.loaded() ? 1 : 0, ui.audio.beats ? ui.audio.beats->bpm : 0.0, ui.tap.count(), beat_snap_name(ui.beat_snap),
                static_cast<double>(model.doc.exaggerate), model.doc.tempo ? model.doc.tempo->settings().changes.size() : size_t{0},
                ui.audio.playback && ui.audio.playback->audible() ? 1 : 0);
  text += line;
  text += "geometry status " + (model.status.empty() ? std::string("-") : model.status) + "\n";
  text += direct_geometry(ui, k);
  if (model.selection.active && static_cast<size_t>(model.selection.active->index) < model.doc.timeline.track(model.selection.active->track).keys.size()) {
    const Key& a = model.doc.timeline.track(model.selection.active->track).keys[static_cast<size_t>(model.selection.active->index)];
    std::snprintf(line, sizeof line, "geometry active %d %d t %.6f p %.6f %.6f %.6f\n", static_cast<int>(model.selection.active->track),
                  model.selection.active->index, a.time, a.position.x, a.position.y, a.position.z);
  } else {
    std::snprintf(line, sizeof line, "geometry active none\n");
  }
  text += line;
  std::snprintf(line, sizeof line, "geometry rows_scroll_max %.1f\ngeometry menu %s\ngeometry marker_line %d follow %d\n", ui.rows_scroll_max * k,
                ui.open_menu.empty() ? "-" : ui.open_menu.c_str(), ui.marker_line ? 1 : 0, ui.follow ? 1 : 0);
  text += line;
  for (const auto& s : ui.handle_spots) {
    std::snprintf(line, sizeof line, "geometry handle track %d key %d handle %d x %.3f y %.3f ux %.9g uy %.9g\n", static_cast<int>(s.key.track),
                  s.key.index, s.handle, s.at.x * k, s.at.y * k, s.units.x / k, s.units.y / k);
    text += line;
  }
  if (text == last) return;
  last = text;
  std::fputs(text.c_str(), stdout);
  std::fputs("geometry end\n", stdout);
  std::fflush(stdout);
}

}  // namespace meihua::ui
