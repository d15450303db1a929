// `meihua edit [FILE] [--screenshot PATH --after-frames N] [--bench-frames N]`: the
// editor window (ui/). Without FILE it opens the built-in demo (saving asks for a name).
#include "app/command.h"

#if MEIHUA_HAS_UI
#include "core/choreography/demo_performance.h"
#include "ui/commands.h"
#include "ui/editor_app.h"

#include <array>
#include <cstdio>
#include <filesystem>

namespace meihua::app {
namespace {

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
  if (a.options.after_frames < 1) throw CommandError(kExitUsage, "edit: --after-frames must be >= 1");
  if (a.options.bench_frames < 0) throw CommandError(kExitUsage, "edit: --bench-frames must be >= 0");
  if (!(a.options.autosave_interval > 0.0)) throw CommandError(kExitUsage, "edit: --autosave must be > 0 seconds");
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
      sub.add_option("--after-frames", a->options.after_frames, "Frames before the screenshot (default 5)");
      sub.add_option("--bench-frames", a->options.bench_frames, "Time this many frames (playing, no vsync) and print median/p95");
      sub.add_option("--width", a->options.width, "Window width (default 1280)");
      sub.add_option("--height", a->options.height, "Window height (default 720)");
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
