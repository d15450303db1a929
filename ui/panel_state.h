// meihua editor: the panels' own state, kept in EditorUi (ui/editor_ui.h): what a panel
// remembers between frames (its fields, a gesture in progress, which panels are open) and
// what it caches of the document (recomputed when the history's revision changes). Not
// part of the file, not undone.
#pragma once

#include "render/scene.h"
#include "ui/direct_state.h"
#include "ui/routine_commands.h"

#include <imgui.h>

#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

namespace meihua::ui {

struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
};

// The routine panel's fields.
struct RoutinePanelState {
  int goal[2] = {0, 0};
  uint64_t merge = 0;
};

// File > Open...'s dialog.
struct OpenDialogState {
  bool ask = false;
  char path[512] = {};
  std::string error;
};

// The rhythm panel's fields.
struct RhythmPanelState {
  char audio_path[1024] = "";
  uint64_t merge = 0;
  bool synced = false;
};

// The stage panel's fields.
struct StagePanelState {
  float add_at[2] = {0.0f, 0.0f};
  float add_height = 1.5f;
  uint64_t merge = 0;
};

// A left-button gesture in the viewport's stage mode (ui/stage_viewport.cpp).
struct ViewportDrag {
  bool pressed = false;      // the left button went down in the viewport
  ImVec2 press{};
  int pole = -1;             // dragging this pole
  float plane_y = 0.0f;      // in the plane through the point grabbed
  glm::vec2 offset{0.0f};    // pole axis minus the grabbed point (x, z)
  uint64_t merge = 0;
  bool moved = false;
};

// The viewport as drawn last frame: its region and camera (for picking and the window
// tests' geometry) and the pole under the mouse.
struct ViewportSeen {
  ImVec2 o{}, size{1, 1};
  render::OrbitCamera camera;
  int hovered_pole = -1;
};

// The first routine item that does not generate, for the state of the document `key` names.
struct ProblemCache {
  std::tuple<uint64_t, size_t, const Performance*, size_t, size_t> key{~uint64_t{0}, 0, nullptr, 0, 0};
  ItemProblem problem;
};
// The selected item's own hand edits (said before a change: they go with it).
struct ItemEditsCache {
  std::tuple<uint64_t, size_t, const Performance*, size_t> key{~uint64_t{0}, 0, nullptr, 0};
  std::vector<std::string> edits;
};
// The first item that does not generate, for the window tests' "geometry direct state" line.
struct GeometryProblemCache {
  std::tuple<uint64_t, size_t, size_t, size_t, std::string> key;
  ItemProblem problem;
};

struct PanelState {
  bool routine_open = false, stage_open = false, rhythm_open = false;  // View > ... panel
  DirectState direct;                   // directing: stage mode, selected pole and items, picks, the plan
  RoutinePanelState routine;
  OpenDialogState open_dialog;
  RhythmPanelState rhythm;
  StagePanelState stage;
  ViewportDrag viewport_drag;
  ViewportSeen viewport_seen;
  std::map<std::string, Rect> direct_rects;  // note_direct_rect: widgets for the window tests
  ProblemCache routine_problem;
  ItemEditsCache item_edits;
  GeometryProblemCache geometry_problem;
  std::string last_geometry;            // --print-geometry prints only when it changes
};

}  // namespace meihua::ui
