// meihua editor: the state of the window's panels (ImGui side) and the panel functions.
//
// A panel is a function over EditorUi: it reads the model, draws with ImGui, and changes
// the document only by calling ui/commands.h. Gesture state (drags in progress), the
// camera and the curve view live here, not in the model: they are not part of the file.
#pragma once

#include "core/sampler.h"
#include "render/scene.h"
#include "ui/commands.h"

#include <imgui.h>

#include <string>

namespace meihua::ui {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
};

// Fixed tiling of the window (no docking in ImGui 1.86): the same layout for the same
// window size, so the window tests know where everything is.
struct Layout {
  Rect menu, viewport, curves, jump, timeline, status;
};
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
  double curve_t0 = 0.0, curve_t1 = 1.0;
  float curve_v0 = 0.0f, curve_v1 = 1.0f;
  bool curve_needs_frame = true;   // reframe: around the active key, or ...
  bool curve_frame_all = true;     // ... the whole track
  TrackId curve_framed_track = TrackId::kCount;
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
};

// A fixed panel window over `rect`: no move, resize, collapse or background of its own
// (the swapchain is cleared to WindowBg, so lavapipe blends no window-sized layer),
// plus `extra` flags. Returns false (after ImGui::End) when there is nothing to draw;
// otherwise the caller draws and calls ImGui::End.
bool begin_panel(const char* name, const Rect& rect, ImGuiWindowFlags extra = 0);

// Every panel draws into its rect of the layout.
void draw_menu_bar(EditorUi& ui);
void draw_viewport(EditorUi& ui);   // overlays + camera input; the 3D image is copied in underneath
void draw_timeline(EditorUi& ui);
void draw_curves(EditorUi& ui);
void draw_jump_panel(EditorUi& ui);
void draw_status_bar(EditorUi& ui);
void draw_modals(EditorUi& ui);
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
