// meihua editor: the window. GLFW + a Vulkan swapchain + Dear ImGui 1.86, the scene
// renderer's image copied into the viewport's region of each swapchain image before
// ImGui's pass (1.86's Vulkan backend cannot show user textures).
#pragma once

#include "ui/editor_model.h"
#include "ui/result.h"

#include <array>
#include <string>
#include <vector>

namespace meihua::ui {

struct EditorOptions {
  int width = 1280, height = 720;   // window size in screen coordinates, >= 320 x 240
  std::string screenshot;           // non-empty: write the window (UI included) to this PNG ...
  int after_frames = 5;             // ... after this many frames, then exit (>= 1)
  int bench_frames = 0;             // > 0: time this many frames (playing, no vsync), then exit
  double autosave_interval = 30.0;  // seconds of edits between autosaves, > 0
  bool offer_recovery = true;       // ask to recover a newer autosave file at start
  double viewport_scale = 1.0;      // the 3D view renders at this fraction of its size, (0, 1]
  double ui_scale = 0.0;            // the UI's size (fonts, widgets, layout) in [0.5, 4]; 0 follows
                                    // the monitor's content scale (DPI), also when it changes
  bool print_geometry = false;      // window tests: print where the timeline and the curve handles
                                    // are on screen (stdout, a line each time it changes)
};

// What a run of the editor came to: its status (ok; or the exit code and one line: 1 a
// failure, validation errors included; 2 a bad option; 3 no display or device) and, when
// benching, the timed frames.
struct EditorRun {
  Result status;
  std::vector<double> frame_ms;     // bench: wall time of each timed frame
  // bench: per timed frame, ms spent in: 0 events + UI, 1 waiting for the previous frame
  // (GPU), 2 pose + scene update, 3 acquire, 4 record + submit, 5 present (on lavapipe
  // this waits for the frame to be drawn, then hands the image to the X server).
  std::vector<std::array<double, 6>> phase_ms;
  // bench: per timed frame, GPU ms (timestamps) of: 0 the 3D scene, 1 clearing and copying
  // it into the swapchain image, 2 ImGui's pass. Empty when the device has no timestamps.
  std::vector<std::array<double, 3>> gpu_ms;
  // bench: per timed frame, the vertices and indices ImGui drew (what its pass costs).
  std::vector<std::array<double, 2>> ui_geometry;
  uint64_t validation_errors = 0;
};

// Runs the editor on `model` (already holding the document) until the window closes
// (asking first when there are unsaved edits), the screenshot is written or the bench
// frames are done.
EditorRun run_editor(EditorModel& model, const EditorOptions& options);

// Median and 95th percentile of frame times (ms); 0 for an empty list.
struct FrameStats {
  double median = 0.0, p95 = 0.0, mean = 0.0;
};
FrameStats frame_stats(std::vector<double> frame_ms);

}  // namespace meihua::ui
