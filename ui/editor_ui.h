// meihua editor: the state of the window's panels (ImGui side) and the panel functions.
//
// A panel is a function over EditorUi: it reads the model, draws with ImGui, and changes
// the document only by calling ui/commands.h. Gesture state (drags in progress), the
// camera and the curve view live here, not in the model: they are not part of the file.
#pragma once

#include "core/anim/sampler.h"
#include "render/scene.h"
#include "ui/commands.h"
#include "ui/curve_view.h"
#include "ui/editor_audio.h"
#include "ui/key_taps.h"
#include "ui/onion.h"
#include "ui/panel_state.h"
#include "ui/rhythm.h"

#include <imgui.h>

#include <string>

namespace meihua::ui {

// Fixed tiling of the window (no docking in ImGui 1.86): the same layout for the same
// window size, so the window tests know where everything is.
struct Layout {
  Rect menu, viewport, curves, jump, timeline, status;
};
// The smallest window (logical units) at which every panel has room for its content; the
// window cannot be made smaller. Below it (a window manager that ignores the limit) the
// panels still tile the window without overlapping, only tighter.
constexpr float kMinWindowWidth = 800.0f;
constexpr float kMinWindowHeight = 500.0f;
Layout compute_layout(float width, float height);

// Geometry of the timeline panel, shared by drawing and the window tests' arithmetic.
struct TimelineGeometry {
  static constexpr float kHeaderWidth = 132.0f;  // track names
  static constexpr float kToolbarHeight = 28.0f;
  static constexpr float kRulerHeight = 24.0f;
  static constexpr float kRowHeight = 19.0f;     // jumps row, then one per track
  float keys_x = 0, ruler_y = 0, rows_y = 0, width = 0;  // screen pixels
  float row_y(int row) const { return rows_y + kRowHeight * static_cast<float>(row); }  // row 0 = jumps
  float track_y(TrackId t) const { return row_y(1 + static_cast<int>(t)) + 0.5f * kRowHeight; }
};

enum class TimelineGesture { none, scrub, pending_keys, keys, box, pan };

struct EditorUi {
  EditorModel* model = nullptr;
  Skeleton skeleton;
  PoseSample pose;                 // at the playhead, refreshed every frame
  render::OrbitCamera camera;
  bool camera_framed = false;
  Layout layout;
  Rect viewport_pixels;            // inner region the 3D image is copied into (framebuffer pixels)

  // timeline gestures
  TimelineGesture gesture = TimelineGesture::none;
  KeyDrag key_drag;
  ImVec2 press{};                  // mouse position at the press
  TimelineGeometry timeline;
  bool grab = false;               // G: keys follow the mouse until click / Enter
  uint64_t grab_revision = 0;
  float grab_mouse_x = 0;

  // curve editor
  int channel = -1;                // -1 auto, 0..2 x y z, 3 yaw
  CurveView curve;                 // the plot's range; follows the track, channels and active key
  bool curve_needs_frame = true;   // reframe now: around the active key, or ...
  bool curve_frame_all = true;     // ... the whole track
  Rect curve_plot;                 // the plot's rectangle this frame (logical pixels)
  // dragging a key point in the plot: time (like the timeline) and the channel's value
  bool point_dragging = false, point_moved = false;
  KeyDrag point_drag;
  KeyRef point_key{};
  int point_channel = 0;
  ImVec2 point_press{};
  glm::vec3 point_position{0.0f};
  float point_yaw = 0.0f;
  std::vector<TrackValue> curve_values;  // the curve's samples (kept to reuse their memory)
  HandleDrag handle_drag;
  bool handle_dragging = false;
  ImVec2 handle_press{};
  glm::vec2 handle_units{1.0f};    // unit-square size of one pixel (x, y) at the press
  uint64_t field_merge = 0;        // numeric fields: one undo entry per edit gesture
  struct HandleSpot {
    KeyRef key;
    int handle = 1;
    ImVec2 anchor, at;  // screen pixels
    glm::vec2 units{1.0f};  // unit-square size of one pixel (x, y)
  };
  std::vector<HandleSpot> handle_spots;  // drawn this frame
  std::vector<ImVec2> curve_points;      // the curve editor's polyline (kept to reuse its memory)

  Rect insert_button, readout_rect;  // where the toolbar put them this frame (window tests)
  Rect rows_visible;                 // the timeline rows' visible region (they scroll under the ruler)
  float rows_scroll_max = 0.0f;      // > 0: the rows do not fit and the scrollbar shows

  // viewport: camera follow, onion skin, trails
  bool pose_valid = false;          // `pose` holds a sampled pose (after the first frame)
  bool follow = false;              // the camera follows the performer (C)
  bool frame_performer_request = false;  // shift+F
  render::CameraFollow follower;
  bool onion_skin = false, motion_trails = false;
  std::vector<GhostPose> ghosts;
  uint64_t onion_revision = ~uint64_t{0};
  double onion_time = -1.0;
  MotionTrails trails;
  std::vector<ImVec2> overlay_points;
  bool marker_line = false;         // the selected key's marker is tied to the body by a line
  bool curve_plot_hovered = false;
  bool show_keys = false;           // Help > Keys overlay
  // rhythm: the drum, the beat grid, snapping, tap tempo
  EditorAudio audio;
  BeatSnap beat_snap = BeatSnap::beat;  // with a tempo map: keys and the playhead snap to it
  TapTempo tap;
  uint64_t tap_merge = 0;           // one undo entry per run of taps
  bool show_waveform = true;
  std::vector<KeyTap> taps;         // key presses since the last frame (GLFW callback)
  Rect jump_text, status_message, status_frame_time;  // window tests: where the lines ended up
  float jump_content_bottom = 0.0f;
  std::string open_menu;            // the menu open this frame ("" none), window tests
  std::vector<std::pair<std::string, Rect>> menu_labels;  // the menu bar's titles this frame
  std::string menu_hover_opened;    // the open menu was opened by hovering its title
  Rect all_button, v0_slider;
  Rect active_point;               // the active key's dot in the curve plot (w = 0: not shown)

  // jump panel
  uint64_t jump_merge = 0;

  // window requests and modals
  bool quit = false;                // leave the main loop
  bool ask_close = false;           // open the unsaved-changes modal
  bool ask_recover = false;         // open the autosave-recovery modal
  bool ask_save_as = false;
  bool quit_after_save = false;
  char save_as_path[512] = {};
  std::string recover_path;

  // the panels' own state and caches (ui/panel_state.h)
  PanelState panels;
};

// A fixed panel window over `rect`: no move, resize, collapse or background of its own
// (the swapchain is cleared to WindowBg, so lavapipe blends no window-sized layer),
// plus `extra` flags. Returns false (after ImGui::End) when there is nothing to draw;
// otherwise the caller draws and calls ImGui::End.
bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra = 0);
// The next window's position and size: `rect`.
void place(const Rect& r);

// SameLine() when an item `width` wide still fits on the current line, else a new line
// (a narrow panel wraps its widgets instead of cutting them off).
void same_line_if_fits(float width);
// Text that fits `width` (ellipsised with "..." when not; the whole text as a tooltip on
// hover). Returns true when it had to shorten it.
bool text_fitted(const char* text, float width, ImU32 color = 0);
// The last item's rectangle (ImGui::GetItemRectMin / Max).
Rect item_rect();

// Every panel draws into its rect of the layout.
void draw_menu_bar(EditorUi& ui);
void draw_viewport(EditorUi& ui);   // overlays + camera input; the 3D image is copied in underneath
void draw_timeline(EditorUi& ui);
void draw_curves(EditorUi& ui);
void draw_jump_panel(EditorUi& ui);
void draw_status_bar(EditorUi& ui);
// The Rhythm panel (tempo map, tap tempo, the drum and its beats), its View menu item, and
// what the timeline draws of the beat: the bar and beat lines and the waveform behind the
// rows, and the snap selector in its toolbar.
void draw_rhythm_panel(EditorUi& ui);
void draw_rhythm_rows(EditorUi& ui, ImDrawList* dl, float left, float right, float top, float bottom);
void draw_snap_selector(EditorUi& ui);
// T: one tap of tap tempo at `clock` (seconds of wall time).
void tap_tempo(EditorUi& ui, double clock);
// `t` snapped to the beat when snapping is on (and the document has a tempo map) and
// `free` is not set (ctrl held).
double beat_snapped(const EditorUi& ui, double t, bool free);
// A key drag's offset that puts its anchor key on the beat (the same when not snapping).
double beat_snapped_delta(const EditorUi& ui, const KeyDrag& drag, double delta, bool free);
bool beat_snapping(const EditorUi& ui, bool free);
void draw_modals(EditorUi& ui);
void draw_keys_overlay(EditorUi& ui);  // Help > Keys (F1): every shortcut
// Blender-style shortcuts (space, I, X/Delete, G, Home, arrows, ctrl+Z/ctrl+shift+Z, ctrl+S,
// ctrl+C/ctrl+V, A) when no text field has the keyboard.
void handle_shortcuts(EditorUi& ui);
// Save, or ask for a file name first.
void request_save(EditorUi& ui);
// Shows every key of the timeline.
void frame_all(EditorUi& ui);

// Poser colours for the diamonds (RGBA, ImGui packing).
ImU32 poser_color(Poser poser);

}  // namespace meihua::ui
