// The keyboard shortcuts (Blender-style) when no text field has the keyboard, and G grab.
#include "ui/editor_ui.h"

#include <imgui_internal.h>
#include <GLFW/glfw3.h>
#include <algorithm>
#include <cmath>
#include <vector>

namespace meihua::ui {
namespace {

void cancel_grab(EditorUi& ui) {
  if (!ui.grab) return;
  end_drag(*ui.model);
  if (ui.model->history.revision() != ui.grab_revision) undo(*ui.model);
  ui.grab = false;
}

}  // namespace

void handle_shortcuts(EditorUi& ui) {
  EditorModel& m = *ui.model;
  const ImGuiIO& io = ImGui::GetIO();
  const double duration = m.duration();
  const std::vector<KeyTap> taps = std::move(ui.taps);
  ui.taps.clear();
  auto tapped = [&](int key) {
    for (const KeyTap& t : taps) {
      if (t.key == key && !t.repeat) return true;
    }
    return false;
  };
  // G grab runs over frames: the keys follow the mouse until a click or Enter confirms
  // it, Esc or a right click cancels it.
  if (ui.grab) {
    const double delta = (io.MousePos.x - ui.grab_mouse_x) / m.view.pixels_per_second;
    drag_keys(m, ui.key_drag, beat_snapped_delta(ui, ui.key_drag, delta, io.KeyCtrl), io.KeyCtrl || beat_snapping(ui, io.KeyCtrl));
    if (ImGui::IsMouseClicked(ImGuiMouseButton_Left) || tapped(GLFW_KEY_ENTER) || tapped(GLFW_KEY_KP_ENTER)) {
      end_drag(m);
      ui.grab = false;
    } else if (ImGui::IsMouseClicked(ImGuiMouseButton_Right) || tapped(GLFW_KEY_ESCAPE)) {
      cancel_grab(ui);
    }
    return;
  }
  // A dialog has the keyboard; a text field too.
  if (io.WantTextInput || ImGui::GetTopMostPopupModal() != nullptr) return;
  // An open menu (a popup that is not a dialog): Esc closes it; every other shortcut still
  // works under it (space plays, the arrows step).
  if (ImGui::IsPopupOpen(nullptr, ImGuiPopupFlags_AnyPopupId) && tapped(GLFW_KEY_ESCAPE)) {
    ImGui::ClosePopupsOverWindow(nullptr, false);
    return;
  }
  if (ui.show_keys && tapped(GLFW_KEY_ESCAPE)) ui.show_keys = false;
  for (const KeyTap& t : taps) {
    const bool ctrl = (t.mods & GLFW_MOD_CONTROL) != 0, shift = (t.mods & GLFW_MOD_SHIFT) != 0, alt = (t.mods & GLFW_MOD_ALT) != 0;
    if (ctrl) {
      switch (t.key) {
        case GLFW_KEY_Z: shift ? redo(m) : undo(m); break;
        case GLFW_KEY_Y: redo(m); break;
        default: break;
      }
      if (t.repeat) continue;
      switch (t.key) {
        case GLFW_KEY_S: request_save(ui); break;
        case GLFW_KEY_Q:
          if (m.dirty()) ui.ask_close = true;
          else ui.quit = true;
          break;
        case GLFW_KEY_C: copy_selected(m); break;
        case GLFW_KEY_V: paste(m, m.view.playhead); break;
        default: break;
      }
      continue;
    }
    // Keys that repeat while held.
    switch (t.key) {
      case GLFW_KEY_LEFT: m.view.step_frames(-1, duration); break;
      case GLFW_KEY_RIGHT: m.view.step_frames(1, duration); break;
      case GLFW_KEY_UP:
      case GLFW_KEY_DOWN:
        if (auto k = adjacent_key_time(m.doc, m.view.playhead, t.key == GLFW_KEY_UP ? -1 : +1)) {
          m.view.playing = false;
          m.view.playhead = std::clamp(*k, 0.0, std::max(duration, 0.0));
        }
        break;
      default: break;
    }
    if (t.repeat) continue;
    switch (t.key) {
      case GLFW_KEY_SPACE: m.view.toggle_play(duration); break;
      case GLFW_KEY_I: insert_key(m, m.selection.track, m.view.playhead); break;
      case GLFW_KEY_X:
      case GLFW_KEY_DELETE: delete_selected(m); break;
      case GLFW_KEY_HOME: frame_all(ui); break;
      case GLFW_KEY_A:
        if (alt) m.selection.clear();
        else m.selection.select_all(m.doc);
        break;
      case GLFW_KEY_F:
        if (shift) ui.frame_performer_request = true;
        else ui.camera_framed = false, ui.follow = false;
        break;
      case GLFW_KEY_C: ui.follow = !ui.follow; break;
      case GLFW_KEY_O: ui.onion_skin = !ui.onion_skin; break;
      case GLFW_KEY_T:
        if (shift) ui.motion_trails = !ui.motion_trails;
        else tap_tempo(ui, t.time);
        break;
      case GLFW_KEY_F1: ui.show_keys = !ui.show_keys; break;
      case GLFW_KEY_LEFT_BRACKET: m.view.set_in(m.view.playhead, duration); break;
      case GLFW_KEY_RIGHT_BRACKET: m.view.set_out(m.view.playhead, duration); break;
      case GLFW_KEY_BACKSLASH: m.view.clear_range(); break;
      case GLFW_KEY_COMMA:
      case GLFW_KEY_PERIOD: {
        static constexpr double kSpeeds[] = {0.25, 0.5, 0.75, 1.0, 1.5, 2.0};
        size_t i = 0;
        while (i + 1 < std::size(kSpeeds) && kSpeeds[i] < m.view.speed - 1e-9) ++i;
        if (t.key == GLFW_KEY_COMMA && i > 0) --i;
        else if (t.key == GLFW_KEY_PERIOD && kSpeeds[i] <= m.view.speed + 1e-9 && i + 1 < std::size(kSpeeds)) ++i;
        m.view.set_speed(kSpeeds[i]);
        break;
      }
      case GLFW_KEY_G:
        if (ui.gesture == TimelineGesture::none) {
          ui.grab_revision = m.history.revision();
          if (begin_key_drag(m, ui.key_drag, m.ripple)) {
            ui.grab = true;
            ui.grab_mouse_x = io.MousePos.x;
            m.status = "grab: move the mouse, click or Enter to confirm, Esc to cancel (ctrl: no snapping)";
          }
        }
        break;
      default: break;
    }
  }
}

}  // namespace meihua::ui
