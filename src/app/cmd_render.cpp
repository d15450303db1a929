// `meihua render [FILE] --out DIR ...`: the scene headless (offscreen Vulkan, no window,
// no display) to frame_NNNNN.png, optionally an MP4 through ffmpeg.
#include "app/command.h"
#include "app/arg_checks.h"
#include "app/render_checks.h"
#include "app/render_command.h"
#include "app/spawn.h"
#include "app/video_audio.h"
#include "app/video_output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace meihua::app {

std::string frame_file_name(int64_t frame) {
  char name[40];
  std::snprintf(name, sizeof(name), "frame_%05lld.png", static_cast<long long>(frame));
  return name;
}

void encode_video(const std::string& frames_dir, VideoOutput& output, const Performance& performance,
                  const std::string& performance_path, double fps, int64_t first, int64_t frames, const char* who) {
  if (!find_program("ffmpeg")) {
    throw CommandError(kExitFailure, std::string(who) + ": --video needs the ffmpeg command (apt install ffmpeg); the PNG frames are in " +
                                         frames_dir);
  }
  const double seconds = static_cast<double>(frames) / fps;
  // An argument vector, never a shell: no character of a path is interpreted. "file:"
  // keeps ffmpeg from reading a name like "pipe:x" or "-y" as anything but a file.
  std::vector<std::string> argv = {
      "ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", std::to_string(fps),
      "-start_number", std::to_string(first), "-i", (std::filesystem::path(frames_dir) / "frame_%05d.png").string()};
  // The drum the performance names, cut to the rendered frames (app/video_audio.h).
  const VideoAudio drum = video_audio(performance, performance_path);
  if (!drum.warning.empty()) std::fprintf(stderr, "%s\n", drum.warning.c_str());
  for (std::string& a : audio_input_args(drum, static_cast<double>(first) / fps, seconds)) argv.push_back(std::move(a));
  // With sound the output's length (-t, set there) limits the frames: ffmpeg's
  // -frames:v would also cut the audio at its first packets.
  const std::vector<std::string> audio_out = audio_output_args(drum, seconds);
  if (audio_out.empty()) {
    argv.push_back("-frames:v");
    argv.push_back(std::to_string(frames));
  }
  for (const std::string& a : audio_out) argv.push_back(a);
  for (const char* a : {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"}) argv.push_back(a);
  output.encode(std::move(argv));
}

void parse_render_camera(const std::string& text, RenderOptions& o, const char* who) {
  if (text == "follow") {
    o.camera_follow = true;
    return;
  }
  if (text.empty()) return;
  float y = 0, pt = 0, d = 0, tx = 0, ty = 0, tz = 0;
  char extra = 0;
  const int n = std::sscanf(text.c_str(), "%f,%f,%f,%f,%f,%f%c", &y, &pt, &d, &tx, &ty, &tz, &extra);
  if ((n != 3 && n != 6) || !std::isfinite(y) || !std::isfinite(pt) || !(d > 0.0f) || !std::isfinite(d) ||
      std::abs(pt) >= 89.0f || (n == 6 && !(std::isfinite(tx) && std::isfinite(ty) && std::isfinite(tz)))) {
    throw CommandError(kExitUsage, std::string(who) + ": --camera '" + text +
                                       "' is not yaw,pitch,distance[,x,y,z] (degrees, degrees in (-89, 89), metres > 0, "
                                       "the orbited point in metres)");
  }
  o.camera_yaw_deg = y;
  o.camera_pitch_deg = pt;
  o.camera_distance = d;
  if (n == 6) o.camera_target = glm::vec3(tx, ty, tz);
}

int64_t last_render_frame(const Performance& performance, double fps) {
  // A loaded performance is at most kMaxPerformanceSeconds long; the clamp keeps a
  // hand-built one from overflowing the count as well.
  const double duration = std::max(0.0, performance.timeline.duration());
  return static_cast<int64_t>(std::floor(std::min(duration * fps, 1e15) + 1e-9));
}

}  // namespace meihua::app

#if MEIHUA_HAS_RENDER
#include "render/performance_scene.h"
#include "core/io/file_io.h"
#include "core/io/performance_io.h"
#include "render/image_io.h"
#include "render/offscreen.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <mutex>
#include <thread>

namespace meihua::app {
namespace {

// PNG encoding is slower than rendering a frame on lavapipe, so it runs on worker
// threads while the next frame renders; the queue is bounded to cap memory.
class PngWriter {
 public:
  explicit PngWriter(unsigned threads) {
    for (unsigned i = 0; i < threads; ++i) workers_.emplace_back([this] { work(); });
  }
  ~PngWriter() { finish(); }

  void push(std::string path, uint32_t w, uint32_t h, std::vector<uint8_t> rgba) {
    std::unique_lock lock(mutex_);
    space_.wait(lock, [&] { return jobs_.size() < 2 * workers_.size(); });
    jobs_.push_back({std::move(path), w, h, std::move(rgba)});
    ready_.notify_one();
  }
  // Waits for every job; returns the first error ("" if none).
  std::string finish() {
    {
      std::lock_guard lock(mutex_);
      done_ = true;
      ready_.notify_all();
    }
    for (auto& t : workers_) {
      if (t.joinable()) t.join();
    }
    return error_;
  }

 private:
  struct Job {
    std::string path;
    uint32_t w, h;
    std::vector<uint8_t> rgba;
  };
  void work() {
    for (;;) {
      Job job;
      {
        std::unique_lock lock(mutex_);
        ready_.wait(lock, [&] { return done_ || !jobs_.empty(); });
        if (jobs_.empty()) return;
        job = std::move(jobs_.front());
        jobs_.pop_front();
        space_.notify_one();
      }
      std::string error;
      bool written = false;
      try {
        const render::Status s = render::write_png(job.path, job.w, job.h, job.rgba, false);
        written = static_cast<bool>(s);
        error = s.message;
      } catch (const std::bad_alloc&) {
        error = "out of memory encoding " + job.path;
      }
      if (!written) {
        std::lock_guard lock(mutex_);
        if (error_.empty()) error_ = error;
      }
    }
  }
  std::vector<std::thread> workers_;
  std::deque<Job> jobs_;
  std::mutex mutex_;
  std::condition_variable ready_, space_;
  bool done_ = false;
  std::string error_;
};

// Redrawn in place on a terminal; elsewhere (logs, tests) one line at 25/50/75/100 %.
void progress_bar(int done, int total) {
  const int width = 30;
  const int filled = total > 0 ? static_cast<int>(int64_t{done} * width / total) : width;
  if (!isatty(STDERR_FILENO)) {
    const int quarter = total > 0 ? done * 4 / total : 4;
    const int before = total > 0 ? (done - 1) * 4 / total : 3;
    if (quarter != before) std::fprintf(stderr, "render: %d/%d frames\n", done, total);
    return;
  }
  std::fprintf(stderr, "\rrender [%.*s%.*s] %d/%d frames", filled, "##############################", width - filled,
               "..............................", done, total);
  if (done == total) std::fputc('\n', stderr);
  std::fflush(stderr);
}

// What a render was asked for, checked: the performance, the rate and the frames.
struct RenderPlan {
  std::optional<render::PerformanceScene> source;
  double fps = 30.0;
  int64_t first = 0, last = 0;  // inclusive
  unsigned png_workers = 1;
  int total() const { return static_cast<int>(last - first + 1); }  // <= the performance's frames
};

void check_size(const RenderOptions& o) {
  if (o.out_dir.empty()) throw CommandError(kExitUsage, "render: --out DIR is required");
  if (o.width == 0 || o.height == 0 || o.width > kMaxRenderSide || o.height > kMaxRenderSide) {
    throw CommandError(kExitUsage, "render: --size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                                       " is out of range (1.." + std::to_string(kMaxRenderSide) + " each)");
  }
}

render::PerformanceScene load_scene(const std::string& file) {
  if (file.empty()) return render::PerformanceScene();
  PerformanceLoadResult loaded = load_performance(file);
  if (!loaded.ok()) {
    throw CommandError(kExitUsage, loaded.errors.empty() ? file + ": cannot load" : loaded.errors.front().to_string());
  }
  return render::PerformanceScene(std::move(*loaded.performance));
}

// The frame range against the performance's length at `fps`.
void plan_frames(const RenderOptions& o, RenderPlan& plan) {
  const double fps = o.fps > 0.0 ? o.fps : plan.source->fps();
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 1000.0) {
    throw CommandError(kExitUsage, "render: --fps must be in (0, 1000]");
  }
  plan.fps = fps;
  const int64_t last_available = last_render_frame(plan.source->performance(), fps);
  const int64_t first = o.first_frame;
  const int64_t last = o.last_frame < 0 ? last_available : o.last_frame;
  if (first < 0 || last < first) {
    throw CommandError(kExitUsage, "render: --frames " + std::to_string(first) + ":" + std::to_string(last) +
                                       " is not a range A:B with 0 <= A <= B");
  }
  if (last > last_available) {
    throw CommandError(kExitUsage, "render: --frames " + std::to_string(first) + ":" + std::to_string(last) +
                                       " is past the end: the performance has frames 0.." + std::to_string(last_available) +
                                       " at " + short_number(fps) + " fps");
  }
  plan.first = first;
  plan.last = last;
}

RenderPlan plan_render(const RenderOptions& o) {
  check_size(o);
  RenderPlan plan;
  plan.png_workers = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  plan.source.emplace(load_scene(o.file));
  plan_frames(o, plan);
  RenderMemoryPlan memory;  // (the renderer options below, as --quality sets them)
  memory.width = o.width;
  memory.height = o.height;
  memory.samples = o.quality == "final" ? 4 : 1;
  memory.shadow_size = o.quality == "final" ? 4096 : 1024;
  memory.png_workers = plan.png_workers;
  memory.frames = plan.last - plan.first + 1;
  check_render_memory(memory);
  if (o.skinning != "lbs" && o.skinning != "dqs") {
    throw CommandError(kExitUsage, "render: --skinning must be lbs or dqs, not '" + o.skinning + "'");
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  // The temporaries a killed render left (each frame's save does not look for them).
  remove_stale_temporaries_in_folder(o.out_dir);
  if (ec || !std::filesystem::is_directory(o.out_dir)) {
    throw CommandError(kExitFailure, "render: cannot create output directory " + o.out_dir + " (" + ec.message() + ")");
  }
  return plan;
}

// The Vulkan objects of one render, created in order and destroyed in reverse.
class RenderGpu {
 public:
  explicit RenderGpu(const RenderOptions& o) {
    try {
      create(o);
    } catch (...) {
      release();
      throw;
    }
  }
  RenderGpu(const RenderGpu&) = delete;
  RenderGpu& operator=(const RenderGpu&) = delete;
  ~RenderGpu() { release(); }

  // Destroys everything; returns whether the validation layers were on.
  bool release() {
    if (have_renderer_) {
      render::destroyOffscreen(offscreen, device);
      render::destroySceneRenderer(renderer, device);
      have_renderer_ = false;
    }
    if (have_device_) render::destroyDevice(device);
    have_device_ = false;
    const bool validated = have_instance_ && instance.validation;
    if (have_instance_) render::destroyInstance(instance);
    have_instance_ = false;
    return validated;
  }

  render::Instance instance;
  render::Device device;
  render::SceneRenderer renderer;
  render::Offscreen offscreen;

 private:
  void create(const RenderOptions& o) {
    render::InstanceOptions instance_options;
    instance_options.validate = o.validate;
    if (render::Status s = render::createInstance(instance, instance_options); !s) {
      throw CommandError(s.code == render::Status::no_device ? kExitNoDevice : kExitFailure, s.message);
    }
    have_instance_ = true;
    render::DeviceOptions device_options;
    device_options.select = o.device;
    if (render::Status s = render::createDevice(device, instance, device_options); !s) {
      throw CommandError(s.code == render::Status::bad_request ? kExitUsage
                         : s.code == render::Status::no_device ? kExitNoDevice : kExitFailure,
                         s.message);
    }
    have_device_ = true;
    render::RendererOptions renderer_options;
    renderer_options.width = o.width;
    renderer_options.height = o.height;
    renderer_options.skinning = o.skinning == "dqs" ? SkinningMethod::dqs : SkinningMethod::lbs;
    if (o.quality == "final") {
      renderer_options.msaa = 4;
      renderer_options.shadow_map_size = 4096;
      renderer_options.soft_shadows = 1;
    }
    if (render::Status s = render::createSceneRenderer(renderer, device, renderer_options); !s) {
      throw CommandError(kExitFailure, s.message);
    }
    have_renderer_ = true;
    render::createOffscreen(offscreen, device);
  }
  bool have_instance_ = false, have_device_ = false, have_renderer_ = false;
};

// What frame `frame` shows: the performance at its time with the camera the options ask
// for. Depends on the frame number alone (the follow camera too), so chunks splice.
render::SceneFrame scene_at(const RenderOptions& o, const RenderPlan& plan, int64_t frame, float aspect) {
  const double t = static_cast<double>(frame) / plan.fps;
  render::SceneFrame scene = plan.source->frame(t, aspect);
  if (o.camera_yaw_deg) scene.camera.yaw = deg_to_rad(*o.camera_yaw_deg);
  if (o.camera_pitch_deg) scene.camera.pitch = deg_to_rad(*o.camera_pitch_deg);
  if (o.camera_distance) scene.camera.distance = *o.camera_distance;
  if (o.camera_target) scene.camera.target = *o.camera_target;
  if (o.camera_follow) scene.camera = plan.source->follow_camera(t, scene.camera, aspect);
  if (!o.overlays) {  // the editor's marks (the jump's arc), only when asked for
    scene.arcs.clear();
    scene.highlight.reset();
  }
  return scene;
}

// Renders plan's frames to out_dir/frame_NNNNN.png; returns the first write error ("").
std::string render_frames(const RenderOptions& o, const RenderPlan& plan, RenderGpu& gpu) {
  const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
  PngWriter writer(plan.png_workers);
  std::vector<uint8_t> rgba;
  for (int64_t frame = plan.first; frame <= plan.last; ++frame) {
    const render::SceneFrame scene = scene_at(o, plan, frame, aspect);
    render::renderFrame(gpu.offscreen, gpu.device, gpu.renderer, scene, &rgba);
    writer.push((std::filesystem::path(o.out_dir) / frame_file_name(frame)).string(), gpu.renderer.width,
                gpu.renderer.height, std::move(rgba));
    rgba = {};
    if (o.progress) progress_bar(static_cast<int>(frame - plan.first + 1), plan.total());
  }
  return writer.finish();
}

}  // namespace

int render_to_directory(const RenderOptions& o, RenderStats* stats) {
  const RenderPlan plan = plan_render(o);
  // The video's path is checked, and its temporary made, before any frame is rendered.
  VideoOutput video;
  if (!o.video.empty()) video.prepare(o.video);
  std::string write_error;
  {
    RenderGpu gpu(o);
    const auto start = std::chrono::steady_clock::now();
    write_error = render_frames(o, plan, gpu);
    if (stats) {
      stats->frames = plan.total();
      stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      stats->device = gpu.device.info.name;
    }
    const bool validated = gpu.release();
    if (!write_error.empty()) throw CommandError(kExitFailure, "render: " + write_error);
    if (validated && render::validation_counts().errors > 0) {
      throw CommandError(kExitFailure, "render: " + std::to_string(render::validation_counts().errors) +
                                           " Vulkan validation errors (printed above)");
    }
  }
  if (!o.video.empty()) {
    encode_video(o.out_dir, video, plan.source->performance(), o.file, plan.fps, plan.first, plan.total(), "render");
  }
  return kExitOk;
}

namespace {

struct Parsed {
  RenderOptions options;
  std::string frames, size, camera;
};

const bool registered = register_command({"render", "Render the performance headless to PNG frames (and a video)",
    [](CLI::App& sub) {
      auto p = std::make_shared<Parsed>();
      sub.add_option("FILE", p->options.file, "Performance file (default: the built-in demo)");
      sub.add_option("--out", p->options.out_dir, "Output directory for frame_NNNNN.png")->required();
      sub.add_option("--frames", p->frames, "Frame range A:B, inclusive (default: all)");
      sub.add_option("--fps", p->options.fps, "Frames per second (default: the performance's)")
          ->check(finite_in(0.0, 1000.0, "frames per second", true));
      sub.add_option("--size", p->size,
                     "Image size WxH (default 1280x720, each side 1..16384). Needs about 24 bytes a pixel for one frame "
                     "(52 at --quality final), more for many frames, plus about 0.2 GB; refused when the machine has less "
                     "(docs/hardening.md)");
      sub.add_option("--skinning", p->options.skinning, "lbs or dqs")->check(CLI::IsMember({"lbs", "dqs"}));
      sub.add_option("--camera", p->camera,
                     "yaw,pitch,distance[,x,y,z]: degrees, degrees, metres, and the point it orbits (pan), metres; "
                     "or follow: the camera follows the performer, framing it to about half the image, smoothed over a window of "
                     "the motion around each frame's time (so any range of frames matches a longer render)");
      sub.add_option("--quality", p->options.quality,
                     "draft (default: fast) or final (4096 shadow map with filtered edges, 4x MSAA)")
          ->check(CLI::IsMember({"draft", "final"}));
      sub.add_option("--video", p->options.video, "Also encode this MP4 with ffmpeg")->check(non_empty("--video FILE"));
      sub.add_flag("--overlays", p->options.overlays,
                   "Also draw the editor's marks (the arc of the jump in progress or coming next); "
                   "by default a render shows the scene only");
      sub.add_flag("--validate", p->options.validate, "Enable the Vulkan validation layers");
      sub.add_option("--device", p->options.device, "Vulkan device index or name substring (see meihua devices)");
      return [p] {
        RenderOptions o = p->options;
        if (!p->frames.empty()) parse_frame_range(p->frames, o.first_frame, o.last_frame);
        if (!p->size.empty()) parse_image_size(p->size, o.width, o.height);
        parse_render_camera(p->camera, o, "render");
        o.progress = true;
        return render_to_directory(o);
      };
    }, 50});

}  // namespace
}  // namespace meihua::app
#else
namespace meihua::app {
int render_to_directory(const RenderOptions&, RenderStats*) {
  throw CommandError(kExitNoDevice, "this meihua was built without the Vulkan renderer (MEIHUA_WITH_RENDER=OFF)");
}
}  // namespace meihua::app
#endif
