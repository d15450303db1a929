// `meihua export [FILE] --gltf OUT.glb|OUT.gltf [--frames A:B] [--fps N]
//   [--interpolation auto|linear|cubicspline] [--lod N]` and
// `meihua export [FILE] --bvh OUT.bvh [--units m|cm] [--fps N]`: the performance (the
// built-in demo without FILE) as glTF 2.0 (skinned performer, lion head, stage, one
// animation) or BVH (the skeleton's motion). Both may be given at once. Prints what was
// written, which spans were baked and the largest error against `meihua sample`.
#include "app/arg_checks.h"
#include "app/command.h"
#include "app/performance_input.h"
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/choreography/routine_check.h"
#include "export/export_bvh.h"
#include "export/export_gltf.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace meihua::app {
namespace {

struct ExportOptions {
  std::string file, gltf, bvh, frames, interpolation = "linear", units = "m";
  double fps = 0.0;
  int lod = 32;
  bool gltf_only_given = false;  // --interpolation or --lod on the command line
  bool bvh_only_given = false;   // --units on the command line
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && lower(s.substr(s.size() - suffix.size())) == suffix;
}

// Drawn on stderr once an export has run for half a second: redrawn in place on a
// terminal, a line at each quarter elsewhere.
class Progress {
 public:
  explicit Progress(std::string label) : label_(std::move(label)), start_(std::chrono::steady_clock::now()) {}
  void operator()(double f) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (elapsed < 0.5 && f < 1.0) return;
    if (f >= 1.0 && !shown_) return;  // finished quickly: nothing to show
    shown_ = true;
    const int width = 30, filled = static_cast<int>(f * width);
    if (isatty(STDERR_FILENO)) {
      const int percent = static_cast<int>(f * 100.0);
      if (percent == last_percent_) return;
      last_percent_ = percent;
      std::fprintf(stderr, "\r%s [%.*s%.*s] %3d %%", label_.c_str(), filled, "##############################", width - filled,
                   "..............................", static_cast<int>(f * 100.0));
      if (f >= 1.0) std::fputc('\n', stderr);
    } else {
      const int quarter = static_cast<int>(f * 4.0);
      if (quarter > last_quarter_) std::fprintf(stderr, "%s: %d %%\n", label_.c_str(), quarter * 25);
      last_quarter_ = quarter;
    }
    std::fflush(stderr);
  }

 private:
  std::string label_;
  std::chrono::steady_clock::time_point start_;
  bool shown_ = false;
  int last_quarter_ = 0;
  int last_percent_ = -1;
};

// A writable folder for `path`, checked before the work starts (the save itself still
// reports whatever else goes wrong).
void check_writable(const std::string& path) {
  std::filesystem::path p(path);
  std::filesystem::path dir = p.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) throw CommandError(kExitFailure, "export: cannot write " + path + ": it is a folder");
  if (!std::filesystem::is_directory(dir, ec)) {
    throw CommandError(kExitFailure, "export: cannot write " + path + ": the folder " + dir.string() + " does not exist");
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw CommandError(kExitFailure, "export: cannot write " + path + ": the folder " + dir.string() + " is not writable");
  }
}

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", s);
  return buf;
}

// Union of spans, merged, as "a-b s, c-d s, ..." (at most `limit` listed).
std::string span_list(std::vector<TimeSpan> spans, double& total, size_t limit = 8) {
  std::sort(spans.begin(), spans.end(), [](const TimeSpan& a, const TimeSpan& b) { return a.start < b.start; });
  std::vector<TimeSpan> merged;
  for (const TimeSpan& s : spans) {
    if (!merged.empty() && s.start <= merged.back().end + 1e-9) {
      merged.back().end = std::max(merged.back().end, s.end);
    } else {
      merged.push_back(s);
    }
  }
  total = 0.0;
  std::string out;
  for (size_t i = 0; i < merged.size(); ++i) {
    total += merged[i].end - merged[i].start;
    if (i < limit) out += (i ? ", " : "") + seconds(merged[i].start) + "-" + seconds(merged[i].end);
  }
  if (merged.size() > limit) out += ", ... (" + std::to_string(merged.size() - limit) + " more)";
  return merged.empty() ? "none" : out + " s";
}

std::string target_name(int target) { return target == kLionHeadTarget ? "lion_head" : std::string(joint_name(target)); }

void print_bake_report(const AnimationBake& bake, KeyInterpolation mode, double fps) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", fps);
  if (mode != KeyInterpolation::automatic) {
    std::printf("keys: every curve baked at %s fps (%s)\n", buf, std::string(key_interpolation_name(mode)).c_str());
  } else {
    std::printf("keys: cubic-spline pieces where one matches the sampler to 0.1 mm, baked at %s fps elsewhere\n", buf);
    struct Group {
      const char* name;
      std::vector<size_t> curves;
    };
    std::vector<Group> groups(4);
    groups[0].name = "pelvis translation";
    groups[1].name = "pelvis rotation";
    groups[2].name = "other joint rotations";
    groups[3].name = "lion head";
    for (size_t c = 0; c < bake.curves.size(); ++c) {
      const AnimCurve& curve = bake.curves[c];
      const size_t g = curve.target == kLionHeadTarget ? 3
                       : curve.target == joint::pelvis ? (curve.path == AnimCurve::Path::translation ? 0 : 1)
                                                       : 2;
      groups[g].curves.push_back(c);
    }
    for (const Group& g : groups) {
      int exact = 0;
      std::vector<TimeSpan> spans;
      for (size_t c : g.curves) {
        exact += bake.reports[c].exact_pieces;
        spans.insert(spans.end(), bake.reports[c].baked.begin(), bake.reports[c].baked.end());
      }
      double total = 0.0;
      const std::string list = span_list(spans, total);
      std::printf("  %-22s %4d exact pieces; baked %6.2f of %.2f s: %s\n", g.name, exact, total, bake.duration, list.c_str());
    }
  }
  std::printf("largest error against `meihua sample`: %.4f mm (%s at %.3f s), over %zu check points (every key and midway)\n",
              bake.max_error * 1e3, target_name(bake.max_error_target).c_str(), bake.max_error_time, bake.check_points);
}

int run_export(const ExportOptions& o) {
  if (o.gltf.empty() && o.bvh.empty()) throw CommandError(kExitUsage, "export: give --gltf OUT.glb|OUT.gltf and/or --bvh OUT.bvh");
  if (!o.gltf.empty() && !ends_with(o.gltf, ".glb") && !ends_with(o.gltf, ".gltf")) {
    throw CommandError(kExitUsage, "export: --gltf " + o.gltf + ": the name must end in .glb (binary) or .gltf (text)");
  }
  if (!o.bvh.empty() && !ends_with(o.bvh, ".bvh")) throw CommandError(kExitUsage, "export: --bvh " + o.bvh + ": the name must end in .bvh");
  if (o.gltf_only_given && o.gltf.empty()) throw CommandError(kExitUsage, "export: --interpolation and --lod are glTF options: give --gltf OUT too");
  if (o.bvh_only_given && o.bvh.empty()) throw CommandError(kExitUsage, "export: --units is a BVH option: give --bvh OUT too");
  const std::optional<KeyInterpolation> interpolation = parse_key_interpolation(o.interpolation);
  if (!interpolation) {
    throw CommandError(kExitUsage, "export: --interpolation must be auto, linear or cubicspline, not '" + o.interpolation + "'");
  }
  if (o.units != "m" && o.units != "cm") throw CommandError(kExitUsage, "export: --units must be m or cm, not '" + o.units + "'");
  if (o.lod < 6 || o.lod > 512) throw CommandError(kExitUsage, "export: --lod must be in [6, 512] (segments around each ring)");
  if (o.fps != 0.0 && !(o.fps > 0.0 && o.fps <= 1000.0)) throw CommandError(kExitUsage, "export: --fps must be in (0, 1000]");
  int64_t first = 0, last = -1;
  if (!o.frames.empty()) {
    // Decimal digits only, each part up to 2^63 - 1: never wrapped, echoed as given.
    const size_t colon = o.frames.find(':');
    const std::optional<int64_t> a = colon == std::string::npos ? std::nullopt : parse_int(std::string_view(o.frames).substr(0, colon), 0, INT64_MAX);
    const std::optional<int64_t> b = colon == std::string::npos ? std::nullopt : parse_int(std::string_view(o.frames).substr(colon + 1), 0, INT64_MAX);
    if (!a || !b || *b < *a) {
      throw CommandError(kExitUsage, "export: --frames '" + o.frames + "' is not A:B with 0 <= A <= B (e.g. 0:89)");
    }
    first = *a;
    last = *b;
  }

  std::string text;  // the file, read once
  std::optional<Performance> loaded = load_performance_or_demo(o.file, &text);
  if (!loaded) return kExitUsage;
  Performance perf = std::move(*loaded);
  if (!o.file.empty()) {
    const std::vector<PerformanceError> jumps = check_routine_jumps(perf, o.file, text);
    text = std::string();
    if (!jumps.empty()) {
      for (const PerformanceError& e : jumps) std::fprintf(stderr, "%s\n", e.to_string().c_str());
      return kExitUsage;
    }
  }
  const double fps = o.fps > 0.0 ? o.fps : perf.fps;
  double start = 0.0, end = 0.0;
  if (const std::string err = frame_range_seconds(perf, fps, first, last, start, end); !err.empty()) {
    throw CommandError(kExitUsage, "export: " + err);
  }
  // What a format cannot hold is bad input, refused before any work (exit 2).
  const double span_frames = std::floor((end - start) * fps + 1e-6) + 1.0;
  char count[32];
  std::snprintf(count, sizeof count, "%.0f", span_frames);
  if (!o.gltf.empty() && span_frames > kMaxBakeFrames) {
    throw CommandError(kExitUsage, "export: the range has " + std::string(count) + " frames at " + short_number(fps) +
                                       " fps; a glTF export bakes at most " + std::to_string(kMaxBakeFrames) +
                                       " (lower --fps or export part of it with --frames)");
  }
  if (!o.bvh.empty() && span_frames > kMaxBvhFrames) {
    throw CommandError(kExitUsage, "export: the range has " + std::string(count) + " frames at " + short_number(fps) +
                                       " fps; a BVH export writes at most " + std::to_string(kMaxBvhFrames) +
                                       " (lower --fps or export part of it with --frames)");
  }
  if (!o.gltf.empty()) check_writable(o.gltf);
  if (!o.bvh.empty()) check_writable(o.bvh);
  const std::string source = o.file.empty() ? "the demo" : o.file;

  if (!o.gltf.empty()) {
    GltfExportOptions g;
    g.bake.start = start;
    g.bake.end = end;
    g.bake.fps = fps;
    g.bake.interpolation = *interpolation;
    g.lod = o.lod;
    g.binary = ends_with(o.gltf, ".glb");
    Progress progress("export " + o.gltf);
    g.bake.progress = [&](double f) { progress(f); };
    GltfExportReport report;
    if (auto err = export_gltf(perf, o.gltf, g, &report)) throw CommandError(kExitFailure, "export: " + err->message);
    std::printf("wrote %s: %zu bytes; %s, %.2f s from %.3f s (%d frames at %g fps); performer %zu vertices, %zu triangles; "
                "%zu materials; %zu curves, %zu keys\n",
                o.gltf.c_str(), report.bytes, source.c_str(), report.bake.duration, start, report.bake.frames, fps,
                report.performer_vertices, report.performer_triangles, report.materials, report.bake.curves.size(),
                report.keys);
    print_bake_report(report.bake, *interpolation, fps);
  }
  if (!o.bvh.empty()) {
    BvhExportOptions b;
    b.start = start;
    b.end = end;
    b.fps = fps;
    b.centimetres = o.units == "cm";
    Progress progress("export " + o.bvh);
    b.progress = [&](double f) { progress(f); };
    BvhExportReport report;
    if (auto err = export_bvh(perf, o.bvh, b, &report)) throw CommandError(kExitFailure, "export: " + err->message);
    std::printf("wrote %s: %zu bytes; %s, %d frames at %g fps from %.3f s; %d joints, rotations ZXY in degrees, "
                "positions in %s\n",
                o.bvh.c_str(), report.bytes, source.c_str(), report.frames, fps, start, kJointCount, o.units.c_str());
    std::printf("largest error of joint positions rebuilt from it against `meihua sample`: %.4f mm (%s at %.3f s)\n",
                report.max_error * 1e3, std::string(joint_name(report.max_error_joint)).c_str(), report.max_error_time);
  }
  return kExitOk;
}

const bool registered = register_command({"export", "Export the performance as glTF 2.0 (.glb/.gltf) or BVH",
    [](CLI::App& sub) {
      auto o = std::make_shared<ExportOptions>();
      sub.add_option("file", o->file, "Performance file (default: the built-in demo)");
      sub.add_option("--gltf", o->gltf, "Write glTF 2.0: OUT.glb (binary) or OUT.gltf (text, buffer embedded)");
      sub.add_option("--bvh", o->bvh, "Write BVH motion capture: OUT.bvh");
      sub.add_option("--frames", o->frames, "Frame range A:B at --fps, inclusive (default: all); frame A is time 0");
      sub.add_option("--fps", o->fps, "Bake rate, frames per second (default: the performance's)");
      CLI::Option* interpolation = sub.add_option(
          "--interpolation", o->interpolation,
          "glTF keys: linear (default: a key every frame, played alike by every importer), auto (cubic-spline pieces where exact to 0.1 mm, baked elsewhere) or cubicspline (baked with tangents)");
      CLI::Option* lod = sub.add_option("--lod", o->lod, "glTF mesh detail: segments around each ring, 6..512 (default 32)");
      CLI::Option* units = sub.add_option("--units", o->units, "BVH positions and offsets: m (default) or cm");
      return [=] {
        o->gltf_only_given = interpolation->count() > 0 || lod->count() > 0;
        o->bvh_only_given = units->count() > 0;
        return run_export(*o);
      };
    }, 52});

}  // namespace
}  // namespace meihua::app
