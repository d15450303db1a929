// `meihua farm submit|status|mux`: renders a performance as a Slurm job array, one task
// a chunk of frames (each task is `meihua render COPY --out DIR --frames a:b ...`), and
// muxes the frames and the drum into a video in a job that waits for the array.
//
// DIR holds everything a job needs, so it must be on storage every node sees: the
// performance copy (performance.json, and the drum as audio-NAME), the scripts
// (render.sbatch, video.sbatch), the manifest (farm.json), the frames and logs/.
#include "app/command.h"
#include "app/arg_checks.h"
#include "app/farm_plan.h"
#include "app/render_checks.h"
#include "app/render_command.h"
#include "app/spawn.h"
#include "app/video_audio.h"

#include "core/choreography/demo_performance.h"
#include "core/io/file_io.h"
#include "core/io/performance_io.h"
#include "core/io/tempo_io.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>

namespace meihua::app {
namespace {

namespace fs = std::filesystem;

constexpr const char* kManifest = "farm.json";
constexpr const char* kCopy = "performance.json";
constexpr const char* kRenderScript = "render.sbatch";
constexpr const char* kVideoScript = "video.sbatch";
constexpr int64_t kMaxChunkFrames = 1000000000;

struct SubmitOptions {
  std::string file, out_dir, frames, size, camera, video;
  std::string chunk = "150";
  std::string fps;  // as given (forwarded as written, so every task reads the same rate)
  std::string quality = "draft", skinning = "lbs";
  bool overlays = false, dry_run = false;
  std::vector<std::string> sbatch_args;
};

// A CommandError from the render checks, reworded for `who` ("render: --size ..." ->
// "farm submit: --size ...").
template <class F>
void as(const char* who, F&& check) {
  try {
    check();
  } catch (const CommandError& e) {
    std::string m = e.what();
    if (m.rfind("render: ", 0) == 0) m = std::string(who) + ": " + m.substr(8);
    throw CommandError(e.code, m);
  }
}

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw CommandError(kExitFailure, "farm submit: cannot find the meihua binary (/proc/self/exe: " + ec.message() + ")");
  return p.string();
}

std::string absolute(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(path, ec);
  return (ec ? fs::path(path) : p).lexically_normal().string();
}

// DIR as the jobs will see it: absolute, a directory or not there yet, and free of the
// characters Slurm reads in file names (%) or a script line cannot hold (newline).
std::string check_out_dir(const std::string& dir, const char* who, bool must_exist) {
  if (dir.find('%') != std::string::npos || dir.find('\n') != std::string::npos) {
    throw CommandError(kExitUsage, std::string(who) + ": --out " + dir +
                                       ": may not contain '%' (Slurm reads it as a file-name pattern) or a newline");
  }
  const std::string abs = absolute(dir);
  std::error_code ec;
  const fs::file_status st = fs::status(abs, ec);  // links followed
  if (fs::exists(st) && !fs::is_directory(st)) {
    throw CommandError(kExitUsage, std::string(who) + ": " + dir + " is not a directory");
  }
  if (must_exist && !fs::exists(st)) {
    throw CommandError(kExitUsage, std::string(who) + ": " + dir + ": no such directory");
  }
  return abs;
}

// The video path: absolute, in an existing folder, not an existing directory or FIFO.
std::string check_video_path(const std::string& video) {
  const std::string abs = absolute(video);
  std::error_code ec;
  const fs::file_status st = fs::status(abs, ec);
  if (fs::exists(st) && !fs::is_regular_file(st)) {
    throw CommandError(kExitUsage, "farm submit: --video " + video + " exists and is not a regular file");
  }
  const fs::path parent = fs::path(abs).parent_path();
  if (!fs::is_directory(parent, ec)) {
    throw CommandError(kExitUsage, "farm submit: --video " + video + ": the folder " + parent.string() + " does not exist");
  }
  return abs;
}

void check_sbatch_args(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a.size() < 2 || a[0] != '-' || a.find('\n') != std::string::npos) {
      throw CommandError(kExitUsage, "farm submit: --sbatch-arg '" + a +
                                         "' is not one sbatch option (write it as --sbatch-arg --partition=NAME)");
    }
    for (const char* own : {"--array", "-a", "--dependency", "-d", "--parsable", "--wrap", "--output", "-o", "--chdir", "-D"}) {
      const std::string o = own;
      if (a == o || a.rfind(o + "=", 0) == 0 || (o.size() == 2 && a.rfind(o, 0) == 0)) {
        throw CommandError(kExitUsage, "farm submit: --sbatch-arg " + a + ": farm sets " + o + " itself");
      }
    }
  }
}

// The performance to render, or the demo, and the copy that goes into DIR: its drum named
// by a path relative to DIR (the drum itself is copied there too).
struct Source {
  Performance performance;
  std::string audio_from;  // the drum to copy into DIR ("" = none to copy)
  std::string audio_name;  // its name in DIR
};

Source load_source(const std::string& file, const std::string& dir) {
  Source s;
  if (file.empty()) {
    s.performance = make_demo_performance();
  } else {
    PerformanceLoadResult loaded = load_performance(file);
    if (!loaded.ok()) {
      throw CommandError(kExitUsage, "farm submit: " + (loaded.errors.empty() ? file + ": cannot load" : loaded.errors.front().to_string()));
    }
    s.performance = std::move(*loaded.performance);
  }
  if (!s.performance.audio.empty()) {
    const std::string drum = resolve_audio_path(file, s.performance.audio);
    std::error_code ec;
    if (!check_regular_file(drum) && fs::equivalent(fs::path(drum).parent_path().empty() ? "." : fs::path(drum).parent_path(), dir, ec)) {
      s.performance.audio = fs::path(drum).filename().string();  // already in DIR (FILE is DIR's copy)
    } else if (!check_regular_file(drum)) {
      s.audio_from = drum;
      s.audio_name = "audio-" + fs::path(drum).filename().string();
      s.performance.audio = s.audio_name;
    } else {
      s.performance.audio = absolute(drum);  // missing: the video job warns, as render does
    }
  }
  return s;
}

void copy_drum(const Source& s, const std::string& dir) {
  if (s.audio_from.empty()) return;
  const fs::path target = fs::path(dir) / s.audio_name;
  const fs::path temp = fs::path(dir) / ("." + s.audio_name + ".meihua-tmp");
  std::error_code ec;
  fs::copy_file(s.audio_from, temp, fs::copy_options::overwrite_existing, ec);
  if (!ec) fs::rename(temp, target, ec);
  if (ec) {
    fs::remove(temp);
    throw CommandError(kExitFailure, "farm submit: cannot copy the drum " + s.audio_from + " into " + dir + " (" + ec.message() + ")");
  }
}

std::optional<nlohmann::json> read_manifest(const std::string& dir, const char* who) {
  const std::string path = (fs::path(dir) / kManifest).string();
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(path, ec))) return std::nullopt;
  std::string text;
  if (auto e = read_regular_file(path, 16u << 20, text)) {
    throw CommandError(kExitUsage, std::string(who) + ": " + path + ": " + e->message);
  }
  nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "meihua-farm" || !j.contains("frames") ||
      !j["frames"].is_object() || !j.contains("size") || !j["size"].is_array() || j["size"].size() != 2) {
    throw CommandError(kExitUsage, std::string(who) + ": " + path + " is not a meihua farm manifest");
  }
  return j;
}

// The frames, image size and (when `need_fps`) rate a manifest records, checked: `who`
// starts the messages.
struct ManifestFrames {
  FarmChunks chunks;
  uint32_t width = 0, height = 0;
  double fps = 0.0;
};

ManifestFrames manifest_frames(const nlohmann::json& m, const std::string& dir, const char* who, bool need_fps) {
  ManifestFrames f;
  try {
    f.chunks.first = m["frames"].at("first").get<int64_t>();
    f.chunks.last = m["frames"].at("last").get<int64_t>();
    f.chunks.chunk = m["frames"].at("chunk").get<int64_t>();
    f.width = m["size"][0].get<uint32_t>();
    f.height = m["size"][1].get<uint32_t>();
    if (need_fps) f.fps = m.at("fps").get<double>();
  } catch (const nlohmann::json::exception&) {
    throw CommandError(kExitUsage, std::string(who) + ": " + dir + "/" + kManifest + " is not a meihua farm manifest");
  }
  const FarmChunks& c = f.chunks;
  if (c.first < 0 || c.last < c.first || c.chunk < 1 || c.count() > kMaxFarmChunks ||
      (need_fps && (!(f.fps > 0.0) || f.fps > 1000.0))) {
    throw CommandError(kExitUsage, std::string(who) + ": " + dir + "/" + kManifest + (need_fps ? " has an impossible frame range or rate" : " has an impossible frame range"));
  }
  return f;
}

void write_text(const std::string& path, const std::string& text) {
  if (auto e = write_file_atomically(path, text)) throw CommandError(kExitFailure, "farm submit: " + e->message);
}

// Runs sbatch and returns the job id it prints (--parsable: "ID" or "ID;CLUSTER").
std::string sbatch(const std::vector<std::string>& argv) {
  std::string out, err, error;
  const int status = run_program_capture(argv, &out, &err, &error);
  std::string first_error_line = err.substr(0, err.find('\n'));
  if (status != 0) {
    throw CommandError(kExitFailure, "farm submit: sbatch " +
                                         (status < 0 ? "could not run (" + error + ")"
                                                     : "failed (exit status " + std::to_string(status) + ")" +
                                                           (first_error_line.empty() ? "" : ": " + first_error_line)));
  }
  const std::string id = out.substr(0, out.find_first_of(";\n"));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw CommandError(kExitFailure, "farm submit: sbatch printed no job id ('" + out.substr(0, 80) + "')");
  }
  return id;
}

struct SubmitPlan {
  std::string dir, exe, video;
  Source source;
  std::string copy_text, hash;
  double fps = 0.0;
  unsigned width = 1280, height = 720;
  FarmChunks chunks;
  std::vector<std::string> forwarded;  // render options after --out DIR
  std::vector<int64_t> tasks;          // chunks to render
};

// Every option checked before anything is written or submitted.
SubmitPlan plan_submit(const SubmitOptions& o) {
  SubmitPlan p;
  p.dir = check_out_dir(o.out_dir, "farm submit", false);
  const auto chunk = parse_int(o.chunk, 1, kMaxChunkFrames);
  if (!chunk) {
    throw CommandError(kExitUsage, "farm submit: --chunk '" + o.chunk + "' is not a whole number of frames in 1.." +
                                       std::to_string(kMaxChunkFrames));
  }
  RenderOptions render;  // the render checks, on the options every task gets
  as("farm submit", [&] {
    if (!o.size.empty()) parse_image_size(o.size, render.width, render.height);
    parse_render_camera(o.camera, render, "farm submit");
    if (!o.frames.empty()) parse_frame_range(o.frames, render.first_frame, render.last_frame);
  });
  p.width = render.width;
  p.height = render.height;
  check_sbatch_args(o.sbatch_args);
  if (!o.video.empty()) p.video = check_video_path(o.video);
  p.source = load_source(o.file, p.dir);
  p.fps = o.fps.empty() ? p.source.performance.fps : parse_finite(o.fps).value_or(0.0);
  if (!(p.fps > 0.0) || p.fps > 1000.0) throw CommandError(kExitUsage, "farm submit: --fps must be in (0, 1000]");
  const int64_t available = last_render_frame(p.source.performance, p.fps);
  p.chunks.first = render.first_frame;
  p.chunks.last = render.last_frame < 0 ? available : render.last_frame;
  if (p.chunks.last > available) {
    throw CommandError(kExitUsage, "farm submit: --frames " + o.frames + " is past the end: the performance has frames 0.." +
                                       std::to_string(available) + " at " + short_number(p.fps) + " fps");
  }
  p.chunks.chunk = *chunk;
  if (p.chunks.count() > kMaxFarmChunks) {
    const int64_t least = (p.chunks.last - p.chunks.first) / kMaxFarmChunks + 1;
    throw CommandError(kExitUsage, "farm submit: " + std::to_string(p.chunks.count()) + " chunks are more than the " +
                                       std::to_string(kMaxFarmChunks) + " array tasks Slurm allows by default; use --chunk " +
                                       std::to_string(least) + " or more");
  }
  as("farm submit", [&] {
    RenderMemoryPlan memory;
    memory.width = p.width;
    memory.height = p.height;
    memory.samples = o.quality == "final" ? 4 : 1;
    memory.shadow_size = o.quality == "final" ? 4096 : 1024;
    memory.frames = std::min<int64_t>(p.chunks.chunk, p.chunks.last - p.chunks.first + 1);
    check_render_memory(memory);  // this machine stands for a node: a size none could hold is refused here
  });
  p.exe = self_exe();
  p.copy_text = performance_to_json(p.source.performance);
  p.hash = text_hash(p.copy_text);
  if (!o.fps.empty()) p.forwarded.insert(p.forwarded.end(), {"--fps", o.fps});
  p.forwarded.insert(p.forwarded.end(), {"--size", std::to_string(p.width) + "x" + std::to_string(p.height), "--quality",
                                         o.quality, "--skinning", o.skinning});
  if (!o.camera.empty()) p.forwarded.insert(p.forwarded.end(), {"--camera", o.camera});
  if (o.overlays) p.forwarded.push_back("--overlays");
  return p;
}

// Which chunks still need rendering: all of them when DIR's frames came from another
// performance or other options, else those with a frame missing or incomplete.
std::vector<int64_t> chunks_to_render(const SubmitPlan& p) {
  std::vector<int64_t> all(static_cast<size_t>(p.chunks.count()));
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int64_t>(i);
  const std::optional<nlohmann::json> old = read_manifest(p.dir, "farm submit");
  if (!old || old->value("performance_hash", "") != p.hash || old->value("render_options", nlohmann::json()) != nlohmann::json(p.forwarded)) {
    return all;
  }
  return missing_chunks(p.chunks, p.dir, p.width, p.height);
}

nlohmann::json manifest(const SubmitPlan& p, const std::optional<nlohmann::json>& old) {
  nlohmann::json j;
  j["format"] = "meihua-farm";
  j["version"] = 1;
  j["performance"] = kCopy;
  j["performance_hash"] = p.hash;
  j["fps"] = p.fps;
  j["frames"] = {{"first", p.chunks.first}, {"last", p.chunks.last}, {"chunk", p.chunks.chunk}, {"chunks", p.chunks.count()}};
  j["size"] = {p.width, p.height};
  j["render_options"] = p.forwarded;
  j["video"] = p.video.empty() ? nlohmann::json() : nlohmann::json(p.video);
  j["submissions"] = old && old->contains("submissions") && (*old)["submissions"].is_array() ? (*old)["submissions"]
                                                                                           : nlohmann::json::array();
  return j;
}

std::vector<std::string> sbatch_argv(const SubmitOptions& o, const SubmitPlan& p, const std::string& log,
                                     const std::string& script) {
  std::vector<std::string> argv = {"sbatch", "--parsable", "--chdir=" + p.dir,
                                   "--output=" + (fs::path(p.dir) / "logs" / log).string()};
  argv.insert(argv.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  argv.push_back((fs::path(p.dir) / script).string());
  return argv;
}

std::string shown(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    if (!s.empty()) s += ' ';
    s += sh_quote(a);
  }
  return s;
}

nlohmann::json job_status(const std::string& id, const std::string& kind);

// Two submissions writing the same frames at once would race: while a job of the last
// submission to DIR is still queued or running, a new one is refused.
void refuse_while_queued(const std::string& dir) {
  const std::optional<nlohmann::json> old = read_manifest(dir, "farm submit");
  if (!old || !old->contains("submissions") || !(*old)["submissions"].is_array() || (*old)["submissions"].empty() ||
      !find_program("scontrol")) {
    return;
  }
  static const char* const kEnded[] = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY",
                                       "BOOT_FAIL", "DEADLINE", "PREEMPTED"};
  const nlohmann::json& last = (*old)["submissions"].back();
  for (const char* key : {"render_job", "video_job"}) {
    if (!last.contains(key) || !last[key].is_string()) continue;
    const nlohmann::json st = job_status(last[key].get<std::string>(), key);
    if (!st.value("known", false)) continue;
    for (const nlohmann::json& t : st["tasks"]) {
      const std::string state = t.value("state", "");
      if (std::find(std::begin(kEnded), std::end(kEnded), state) == std::end(kEnded)) {
        throw CommandError(kExitUsage, "farm submit: job " + last[key].get<std::string>() + " of the last submission to " +
                                           dir + " is still " + state + " (wait for it, or scancel it)");
      }
    }
  }
}

int run_submit(const SubmitOptions& o) {
  SubmitPlan p = plan_submit(o);
  if (!o.dry_run && !find_program("sbatch")) {
    throw CommandError(kExitNoDevice, "farm submit: no Slurm here (sbatch is not on PATH); --dry-run prints the scripts");
  }
  if (!o.dry_run) refuse_while_queued(p.dir);
  p.tasks = chunks_to_render(p);
  std::vector<std::string> render_argv = {p.exe, "render", (fs::path(p.dir) / kCopy).string(), "--out", p.dir};
  render_argv.insert(render_argv.end(), p.forwarded.begin(), p.forwarded.end());
  const std::string render_text = p.tasks.empty() ? "" : render_script(p.chunks, p.tasks, render_argv);
  const std::string video_text = p.video.empty() ? "" : mux_script(p.exe, p.dir);
  std::vector<std::string> render_cmd = sbatch_argv(o, p, "render_%A_%a.log", kRenderScript);
  std::vector<std::string> video_cmd = sbatch_argv(o, p, "video_%j.log", kVideoScript);
  if (!p.tasks.empty() && !p.video.empty()) video_cmd.insert(video_cmd.begin() + 2, "--dependency=afterok:RENDER_JOB");
  if (o.dry_run) {
    if (!p.tasks.empty()) std::cout << "# " << shown(render_cmd) << "\n" << render_text;
    if (!p.video.empty()) std::cout << (p.tasks.empty() ? "" : "\n") << "# " << shown(video_cmd) << "\n" << video_text;
    if (p.tasks.empty() && p.video.empty()) std::cout << "# nothing to render: every frame is in " << p.dir << "\n";
    return kExitOk;
  }
  if (p.tasks.empty() && p.video.empty()) {
    std::printf("farm: every one of the %lld frames is already in %s; nothing to submit\n",
                static_cast<long long>(p.chunks.last - p.chunks.first + 1), p.dir.c_str());
    return kExitOk;
  }
  std::error_code ec;
  fs::create_directories(fs::path(p.dir) / "logs", ec);
  if (ec) throw CommandError(kExitFailure, "farm submit: cannot create " + p.dir + "/logs (" + ec.message() + ")");
  const std::optional<nlohmann::json> old = read_manifest(p.dir, "farm submit");
  copy_drum(p.source, p.dir);
  write_text((fs::path(p.dir) / kCopy).string(), p.copy_text);
  if (!render_text.empty()) write_text((fs::path(p.dir) / kRenderScript).string(), render_text);
  if (!video_text.empty()) write_text((fs::path(p.dir) / kVideoScript).string(), video_text);
  nlohmann::json m = manifest(p, old);
  write_text((fs::path(p.dir) / kManifest).string(), m.dump(2) + "\n");

  nlohmann::json submission = {{"chunks", p.tasks}};
  std::string render_job;
  if (!p.tasks.empty()) {
    render_job = sbatch(render_cmd);
    submission["render_job"] = render_job;
    std::printf("farm: render job %s: %zu of %lld chunks (array %s), frames %lld..%lld into %s\n", render_job.c_str(),
                p.tasks.size(), static_cast<long long>(p.chunks.count()), array_spec(p.tasks).c_str(),
                static_cast<long long>(p.chunks.first), static_cast<long long>(p.chunks.last), p.dir.c_str());
  }
  // Recorded before the video job is submitted, so a failure there still leaves the
  // render job's id for `farm status`.
  m["submissions"].push_back(submission);
  write_text((fs::path(p.dir) / kManifest).string(), m.dump(2) + "\n");
  if (!p.video.empty()) {
    if (!render_job.empty()) video_cmd[2] = "--dependency=afterok:" + render_job;
    const std::string video_job = sbatch(video_cmd);
    m["submissions"].back()["video_job"] = video_job;
    write_text((fs::path(p.dir) / kManifest).string(), m.dump(2) + "\n");
    std::printf("farm: video job %s%s: %s\n", video_job.c_str(),
                render_job.empty() ? "" : (" (after job " + render_job + ")").c_str(), p.video.c_str());
  }
  return kExitOk;
}

// ---- status ----

// "Key=Value Key=Value ..." (scontrol show job -o), one map per line.
std::vector<std::map<std::string, std::string>> scontrol_jobs(const std::string& job, std::string* problem) {
  std::string out, err, error;
  const int status = run_program_capture({"scontrol", "show", "job", "-o", job}, &out, &err, &error);
  std::vector<std::map<std::string, std::string>> jobs;
  if (status != 0) {
    const std::string line = (status < 0 ? error : err.substr(0, err.find('\n')));
    *problem = line.find("Invalid job id") != std::string::npos ? "no longer known to Slurm (finished a while ago)"
                                                                  : "scontrol: " + line;
    return jobs;
  }
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    std::map<std::string, std::string> fields;
    std::istringstream words(line);
    for (std::string w; words >> w;) {
      const size_t eq = w.find('=');
      if (eq != std::string::npos) fields.emplace(w.substr(0, eq), w.substr(eq + 1));
    }
    if (!fields.empty()) jobs.push_back(std::move(fields));
  }
  return jobs;
}

nlohmann::json job_status(const std::string& id, const std::string& kind) {
  nlohmann::json j = {{"id", id}, {"kind", kind}};
  std::string problem;
  const auto jobs = scontrol_jobs(id, &problem);
  if (!problem.empty()) {
    j["known"] = false;
    j["note"] = problem;
    return j;
  }
  j["known"] = true;
  nlohmann::json tasks = nlohmann::json::array();
  for (const auto& f : jobs) {
    auto get = [&](const char* k) {
      const auto it = f.find(k);
      return it == f.end() ? std::string() : it->second;
    };
    nlohmann::json t = {{"job", get("JobId")}, {"state", get("JobState")}, {"reason", get("Reason")}};
    if (!get("ArrayTaskId").empty()) t["task"] = get("ArrayTaskId");
    if (const auto r = parse_int(get("Restarts"), 0, INT32_MAX)) t["restarts"] = *r;
    tasks.push_back(std::move(t));
  }
  j["tasks"] = tasks;
  return j;
}

int run_status(const std::string& dir_arg, bool json) {
  const std::string dir = check_out_dir(dir_arg, "farm status", true);
  const std::optional<nlohmann::json> m = read_manifest(dir, "farm status");
  if (!m) {
    throw CommandError(kExitUsage, "farm status: " + dir_arg + " has no " + kManifest + " (run meihua farm submit --out " + dir_arg + " first)");
  }
  const ManifestFrames mf = manifest_frames(*m, dir, "farm status", false);
  const FarmChunks& chunks = mf.chunks;
  const uint32_t width = mf.width, height = mf.height;
  nlohmann::json s;
  s["dir"] = dir;
  s["frames_expected"] = chunks.last - chunks.first + 1;
  s["frames_present"] = frames_present(chunks, dir, width, height);
  s["chunks"] = chunks.count();
  s["missing_chunks"] = missing_chunks(chunks, dir, width, height);
  const nlohmann::json video = m->value("video", nlohmann::json());
  if (video.is_string()) {
    std::error_code ec;
    s["video"] = {{"path", video}, {"present", fs::is_regular_file(video.get<std::string>(), ec)}};
  }
  const bool slurm = find_program("scontrol");
  s["slurm"] = slurm ? "reachable" : "not on PATH";
  nlohmann::json jobs = nlohmann::json::array();
  if (m->contains("submissions") && (*m)["submissions"].is_array() && !(*m)["submissions"].empty()) {
    const nlohmann::json& last = (*m)["submissions"].back();
    for (const char* kind : {"render", "video"}) {
      const std::string key = std::string(kind) + "_job";
      if (!last.contains(key) || !last[key].is_string()) continue;
      const std::string id = last[key].get<std::string>();
      jobs.push_back(slurm ? job_status(id, kind) : nlohmann::json{{"id", id}, {"kind", kind}, {"known", false}});
    }
  }
  s["jobs"] = jobs;
  if (json) {
    print_json(s);
    return kExitOk;
  }
  std::printf("%s: %lld of %lld frames (%lld of %lld chunks complete)\n", dir.c_str(),
              static_cast<long long>(s["frames_present"].get<int64_t>()), static_cast<long long>(s["frames_expected"].get<int64_t>()),
              static_cast<long long>(chunks.count() - static_cast<int64_t>(s["missing_chunks"].size())),
              static_cast<long long>(chunks.count()));
  if (s.contains("video")) {
    std::printf("video %s: %s\n", s["video"]["path"].get<std::string>().c_str(), s["video"]["present"].get<bool>() ? "written" : "not yet");
  }
  if (!slurm) std::printf("slurm: not reachable (scontrol is not on PATH)\n");
  for (const nlohmann::json& j : jobs) {
    std::printf("job %s (%s):", j["id"].get<std::string>().c_str(), j["kind"].get<std::string>().c_str());
    if (!j.value("known", false)) {
      std::printf(" %s\n", j.value("note", std::string("state unknown")).c_str());
      continue;
    }
    std::map<std::string, int> states;
    int restarts = 0;
    for (const nlohmann::json& t : j["tasks"]) {
      ++states[t["state"].get<std::string>()];
      restarts += t.value("restarts", 0);
    }
    for (const auto& [state, n] : states) std::printf(" %s %d", state.c_str(), n);
    if (restarts > 0) std::printf(", requeued %d time%s", restarts, restarts == 1 ? "" : "s");
    std::printf("\n");
  }
  return kExitOk;
}

// ---- mux ----

int run_mux(const std::string& dir_arg) {
  const std::string dir = check_out_dir(dir_arg, "farm mux", true);
  const std::optional<nlohmann::json> m = read_manifest(dir, "farm mux");
  if (!m) throw CommandError(kExitUsage, "farm mux: " + dir_arg + " has no " + kManifest);
  if (!m->value("video", nlohmann::json()).is_string()) {
    throw CommandError(kExitUsage, "farm mux: " + dir + " was submitted without --video");
  }
  const ManifestFrames mf = manifest_frames(*m, dir, "farm mux", true);
  const FarmChunks& chunks = mf.chunks;
  const uint32_t width = mf.width, height = mf.height;
  const double fps = mf.fps;
  const int64_t total = chunks.last - chunks.first + 1;
  const int64_t present = frames_present(chunks, dir, width, height);
  if (present != total) {
    throw CommandError(kExitFailure, "farm mux: " + std::to_string(total - present) + " of the " + std::to_string(total) +
                                         " frames are missing in " + dir + " (see meihua farm status)");
  }
  const std::string copy = (fs::path(dir) / kCopy).string();
  PerformanceLoadResult loaded = load_performance(copy);
  if (!loaded.ok()) {
    throw CommandError(kExitUsage, "farm mux: " + (loaded.errors.empty() ? copy + ": cannot load" : loaded.errors.front().to_string()));
  }
  VideoOutput output;
  output.prepare((*m)["video"].get<std::string>());
  encode_video(dir, output, *loaded.performance, copy, fps, chunks.first, total, "farm mux");
  std::printf("farm: %s: %lld frames\n", (*m)["video"].get<std::string>().c_str(), static_cast<long long>(total));
  return kExitOk;
}

const bool registered = register_command({"farm", "Render on a Slurm farm: a job array of frame chunks, then the video",
    [](CLI::App& sub) {
      sub.require_subcommand(1);
      auto o = std::make_shared<SubmitOptions>();
      auto dir = std::make_shared<std::string>();
      auto json = std::make_shared<bool>(false);
      auto which = std::make_shared<std::string>();
      CLI::App* submit = sub.add_subcommand("submit", "Write DIR's scripts and submit the render (and video) jobs with sbatch");
      submit->add_option("FILE", o->file, "Performance file (default: the built-in demo); a copy goes into DIR");
      submit->add_option("--out", o->out_dir, "Folder for the frames, the scripts and the copy; on storage every node sees")
          ->required()->check(non_empty("--out DIR"));
      submit->add_option("--frames", o->frames, "Frame range A:B, inclusive (default: all)");
      submit->add_option("--chunk", o->chunk, "Frames per array task (default 150)");
      submit->add_option("--fps", o->fps, "Frames per second (default: the performance's)")
          ->check(finite_in(0.0, 1000.0, "frames per second", true));
      submit->add_option("--size", o->size, "Image size WxH (default 1280x720)");
      submit->add_option("--quality", o->quality, "draft or final")->check(CLI::IsMember({"draft", "final"}));
      submit->add_option("--camera", o->camera, "As render --camera: yaw,pitch,distance[,x,y,z] or follow");
      submit->add_option("--skinning", o->skinning, "lbs or dqs")->check(CLI::IsMember({"lbs", "dqs"}));
      submit->add_flag("--overlays", o->overlays, "As render --overlays");
      submit->add_option("--video", o->video, "Also encode this MP4 (with the drum) in a job after the frames")
          ->check(non_empty("--video FILE"));
      submit->add_option("--sbatch-arg", o->sbatch_args,
                         "One more sbatch option for both jobs, repeatable, its value after '=': --sbatch-arg --partition=render")
          ->allow_extra_args(false);
      submit->add_flag("--dry-run", o->dry_run, "Print the sbatch commands and scripts; write and submit nothing");
      submit->callback([which] { *which = "submit"; });
      CLI::App* status = sub.add_subcommand("status", "Frames present of frames expected in DIR, and the jobs' Slurm state");
      status->add_option("DIR", *dir, "The folder given to farm submit --out")->required()->check(non_empty("DIR"));
      status->add_flag("--json", *json, "Print JSON");
      status->callback([which] { *which = "status"; });
      CLI::App* mux = sub.add_subcommand("mux", "Encode DIR's frames and drum into the video (the video job runs this)");
      mux->add_option("DIR", *dir, "The folder given to farm submit --out")->required()->check(non_empty("DIR"));
      mux->callback([which] { *which = "mux"; });
      return [o, dir, json, which]() -> int {
        if (*which == "submit") return run_submit(*o);
        if (*which == "status") return run_status(*dir, *json);
        return run_mux(*dir);
      };
    }, 55});

}  // namespace
}  // namespace meihua::app
