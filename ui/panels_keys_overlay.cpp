// Help > Keys (F1): every shortcut in a table over the window.
#include "ui/editor_ui.h"

namespace meihua::ui {

// Every shortcut, for the Help > Keys overlay (and the README).
struct ShortcutLine {
  const char* keys;
  const char* what;
};
constexpr ShortcutLine kShortcuts[] = {
    {"Space", "play / pause (in the preview range when set)"},
    {"Left / Right", "previous / next frame (held: repeats)"},
    {"Up / Down", "previous / next key on any track"},
    {"[  /  ]", "preview range: in / out point at the playhead"},
    {"\\", "clear the preview range"},
    {",  /  .", "playback slower / faster (0.25x to 2x)"},
    {"I", "insert a key on the selected track at the playhead"},
    {"X / Delete", "delete the selected keys"},
    {"G", "grab: the selected keys follow the mouse; click or Enter confirms, Esc cancels"},
    {"A / Alt+A", "select all keys / none"},
    {"Ctrl+C / Ctrl+V", "copy the selected keys / paste them at the playhead"},
    {"Ctrl+Z / Ctrl+Shift+Z, Ctrl+Y", "undo / redo"},
    {"Ctrl+S / Ctrl+Q", "save / quit (asks when there are unsaved edits)"},
    {"Home", "frame the whole routine in the timeline and the track in the curve plot"},
    {"F / Shift+F", "frame the stage / the performer"},
    {"C", "camera follows the performer (smoothed)"},
    {"O / Shift+T", "onion skin (ghosts at the neighbouring keys) / motion trails (feet, lion head)"},
    {"T", "tap tempo: press on the beat (the tempo from the second tap on; while playing at 1x the taps also place the bar lines)"},
    {"F1", "this list"},
    {"Esc", "close a menu, a dialog or this list; cancel a grab"},
    {"Mouse: viewport", "drag orbit, right / middle drag pan, wheel zoom; numpad 4 6 8 2 orbit, +/- zoom, . frame performer"},
    {"Mouse: timeline", "click / shift+click select, drag retime (ctrl: no snapping), drag empty space box select, wheel zoom, shift+wheel or middle drag pan, drag the ruler to scrub"},
    {"Mouse: curve plot", "drag a key point: time and value (shift: one axis, ctrl: no snapping); drag a handle (shift: one axis); ctrl+click adds a key; wheel zooms time"},
};

void draw_keys_overlay(EditorUi& ui) {
  if (!ui.show_keys) return;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(display.x * 0.5f, display.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSizeConstraints(ImVec2(300, 100), ImVec2(display.x - 20, display.y - 20));
  ImGui::SetNextWindowBgAlpha(0.96f);
  if (ImGui::Begin("Keys (F1 or Esc closes)", &ui.show_keys, ImGuiWindowFlags_AlwaysAutoResize | ImGuiWindowFlags_NoCollapse)) {
    if (ImGui::BeginTable("##keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_SizingFixedFit)) {
      for (const ShortcutLine& s : kShortcuts) {
        ImGui::TableNextRow();
        ImGui::TableNextColumn();
        ImGui::TextColored(ImVec4(0.95f, 0.75f, 0.4f, 1.0f), "%s", s.keys);
        ImGui::TableNextColumn();
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + 520.0f);
        ImGui::TextUnformatted(s.what);
        ImGui::PopTextWrapPos();
      }
      ImGui::EndTable();
    }
  }
  ImGui::End();
}

}  // namespace meihua::ui
