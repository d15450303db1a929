// `meihua edit [FILE] [--screenshot PATH --after-frames N] [--bench-frames N]`: the
// editor window (ui/). Without FILE it opens the built-in demo (saving asks for a name).
#include "app/command.h"

#if MEIHUA_HAS_UI
#include "core/choreography/demo_performance.h"
#include "core/io/file_io.h"
#include "ui/commands.h"
#include "ui/editor_app.h"

#include <array>
#include <cstdio>
#include <filesystem>

namespace meihua::app {
namespace {

constexpr int kMaxEditWindowSide = 8192;
constexpr int kMaxEditFrames = 1000000;

struct EditArgs {
  std::string file;
  ui::EditorOptions options;  // the options bind to its fields (defaults: the editor's)
  bool no_recover = false;
};

// "  LABEL: name1 median1, name2 median2, ..." over the columns of per-frame rows.
template <size_t N>
void print_medians(const char* label, const std::array<const char*, N>& names, const std::vector<std::array<double, N>>& rows) {
  std::printf("  %s:", label);
  for (size_t c = 0; c < N; ++c) {
    std::vector<double> column;
    for (const auto& row : rows) column.push_back(row[c]);
    std::printf(" %s %.2f%s", names[c], ui::frame_stats(column).median, c + 1 < N ? "," : "\n");
  }
}

int run_edit(const EditArgs& a) {
  // Every number has a range: a window larger than any screen or swapchain aborts in the
  // driver, a frame count of billions never ends.
  if (a.options.width < 320 || a.options.width > kMaxEditWindowSide || a.options.height < 240 ||
      a.options.height > kMaxEditWindowSide) {
    throw CommandError(kExitUsage, "edit: --width " + std::to_string(a.options.width) + " --height " +
                                       std::to_string(a.options.height) + " is out of range (320.." +
                                       std::to_string(kMaxEditWindowSide) + " by 240.." + std::to_string(kMaxEditWindowSide) + ")");
  }
  if (a.options.after_frames < 1 || a.options.after_frames > kMaxEditFrames) {
    throw CommandError(kExitUsage, "edit: --after-frames must be in [1, " + std::to_string(kMaxEditFrames) + "]");
  }
  if (a.options.bench_frames < 0 || a.options.bench_frames > kMaxEditFrames) {
    throw CommandError(kExitUsage, "edit: --bench-frames must be in [0, " + std::to_string(kMaxEditFrames) + "]");
  }
  if (!(a.options.autosave_interval > 0.0 && a.options.autosave_interval <= 86400.0)) {
    throw CommandError(kExitUsage, "edit: --autosave must be in (0, 86400] seconds");
  }
  if (!(a.options.viewport_scale > 0.0 && a.options.viewport_scale <= 1.0)) {
    throw CommandError(kExitUsage, "edit: --viewport-scale must be in (0, 1]");
  }
  // The screenshot's path is checked before the window opens (a FIFO, a device, a
  // dangling link: core/io/file_io.h).
  if (!a.options.screenshot.empty()) {
    if (auto why = check_save_target(a.options.screenshot)) throw CommandError(kExitUsage, "edit: --screenshot: " + why->message);
  }
  ui::EditorModel model;
  if (a.file.empty()) {
    model.reset(make_demo_performance(), "");
  } else if (!std::filesystem::exists(a.file)) {
    throw CommandError(kExitUsage, "edit: " + a.file + ": no such file (write one with `meihua demo --write " + a.file + "`)");
  } else if (ui::Result r = ui::open_file(model, a.file); !r) {
    throw CommandError(kExitUsage, "edit: " + r.error);
  }
  ui::EditorOptions options = a.options;
  options.offer_recovery = !a.no_recover;
  const ui::EditorRun result = ui::run_editor(model, options);
  if (!result.status) throw CommandError(result.status.exit_code(), result.status.error);
  if (a.options.bench_frames > 0) {
    const ui::FrameStats s = ui::frame_stats(result.frame_ms);
    std::printf("edit bench: %zu frames at %dx%d (viewport scale %.2f), median %.2f ms, p95 %.2f ms, mean %.2f ms\n", result.frame_ms.size(), a.options.width,
                a.options.height, a.options.viewport_scale, s.median, s.p95, s.mean);
    print_medians("median ms by phase", {"events+ui", "gpu wait", "pose+scene", "acquire", "record+submit", "present"},
                  result.phase_ms);
    if (!result.gpu_ms.empty()) print_medians("median GPU ms by pass", {"scene", "clear+copy", "imgui"}, result.gpu_ms);
    if (!result.ui_geometry.empty()) print_medians("median ImGui geometry", {"vertices", "indices"}, result.ui_geometry);
  }
  if (!a.options.screenshot.empty()) std::printf("wrote %s\n", a.options.screenshot.c_str());
  return kExitOk;
}

const bool registered = register_command({"edit", "Open the editor window (timeline, curves, jump panel, 3D viewport)",
    [](CLI::App& sub) {
      auto a = std::make_shared<EditArgs>();
      sub.add_option("file", a->file, "Performance file to edit (default: the built-in demo)");
      sub.add_option("--screenshot", a->options.screenshot, "Write the window to this PNG after --after-frames frames, then exit");
      sub.add_option("--after-frames", a->options.after_frames, "Frames before the screenshot, 1..1000000 (default 5)");
      sub.add_option("--bench-frames", a->options.bench_frames, "Time this many frames (playing, no vsync; up to 1000000) and print median/p95");
      sub.add_option("--width", a->options.width, "Window width, 320..8192 (default 1280)");
      sub.add_option("--height", a->options.height, "Window height, 240..8192 (default 720)");
      sub.add_option("--autosave", a->options.autosave_interval, "Seconds of edits between autosaves to FILE.autosave (default 30)");
      sub.add_flag("--no-recover", a->no_recover, "Do not offer to recover a newer FILE.autosave");
      sub.add_option("--viewport-scale", a->options.viewport_scale, "Render the 3D view at this fraction of its size and scale it up (default 1)");
      sub.add_option("--ui-scale", a->options.ui_scale, "Size of the UI: 0.5 to 4 (default: the monitor's content scale, followed when it changes)")
          ->check(CLI::Range(0.5, 4.0));
      sub.add_flag("--print-geometry", a->options.print_geometry, "Print where the timeline and curve handles are on screen (window tests)");
      return [a] { return run_edit(*a); };
    }, 60});

}  // namespace
}  // namespace meihua::app
#endif
