// `meihua render [FILE] --out DIR ...`: the scene headless (offscreen Vulkan, no window,
// no display) to frame_NNNNN.png, optionally an MP4 through ffmpeg.
#include "app/command.h"
#include "app/arg_checks.h"
#include "app/render_checks.h"
#include "app/render_command.h"
#include "app/spawn.h"
#include "app/video_audio.h"
#include "app/video_output.h"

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

}  // namespace

int render_to_directory(const RenderOptions& o, RenderStats* stats) {
  if (o.out_dir.empty()) throw CommandError(kExitUsage, "render: --out DIR is required");
  if (o.width == 0 || o.height == 0 || o.width > kMaxRenderSide || o.height > kMaxRenderSide) {
    throw CommandError(kExitUsage, "render: --size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                                       " is out of range (1.." + std::to_string(kMaxRenderSide) + " each)");
  }
  const unsigned png_workers = std::max(1u, std::min(4u, std::thread::hardware_concurrency()));
  std::optional<render::PerformanceScene> source;
  if (o.file.empty()) {
    source.emplace();
  } else {
    PerformanceLoadResult loaded = load_performance(o.file);
    if (!loaded.ok()) {
      throw CommandError(kExitUsage, loaded.errors.empty() ? o.file + ": cannot load" : loaded.errors.front().to_string());
    }
    source.emplace(std::move(*loaded.performance));
  }
  const double fps = o.fps > 0.0 ? o.fps : source->fps();
  if (!(fps > 0.0) || !std::isfinite(fps) || fps > 1000.0) {
    throw CommandError(kExitUsage, "render: --fps must be in (0, 1000]");
  }
  // A loaded performance is at most kMaxPerformanceSeconds long; the clamp keeps a
  // hand-built one from overflowing the count as well.
  const int64_t last_available =
      static_cast<int64_t>(std::floor(std::min(source->duration() * fps, 1e15) + 1e-9));
  const int64_t first = o.first_frame;
  const int64_t last = o.last_frame < 0 ? last_available : o.last_frame;
  if (first < 0 || last < first) {
    throw CommandError(kExitUsage, "render: --frames " + std::to_string(first) + ":" + std::to_string(last) +
                                       " is not a range A:B with 0 <= A <= B");
  }
  if (last > last_available) {
    char fps_text[32];
    std::snprintf(fps_text, sizeof(fps_text), "%g", fps);
    throw CommandError(kExitUsage, "render: --frames " + std::to_string(first) + ":" + std::to_string(last) +
                                       " is past the end: the performance has frames 0.." + std::to_string(last_available) +
                                       " at " + fps_text + " fps");
  }
  RenderMemoryPlan memory;  // (the renderer options below, as --quality sets them)
  memory.width = o.width;
  memory.height = o.height;
  memory.samples = o.quality == "final" ? 4 : 1;
  memory.shadow_size = o.quality == "final" ? 4096 : 1024;
  memory.png_workers = png_workers;
  memory.frames = last - first + 1;
  check_render_memory(memory);
  const std::string& skinning = o.skinning;
  if (skinning != "lbs" && skinning != "dqs") {
    throw CommandError(kExitUsage, "render: --skinning must be lbs or dqs, not '" + skinning + "'");
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  // The temporaries a killed render left (each frame's save does not look for them).
  remove_stale_temporaries_in_folder(o.out_dir);
  if (ec || !std::filesystem::is_directory(o.out_dir)) {
    throw CommandError(kExitFailure, "render: cannot create output directory " + o.out_dir + " (" + ec.message() + ")");
  }

  // The video's path is checked, and its temporary made, before any frame is rendered.
  VideoOutput video;
  if (!o.video.empty()) video.prepare(o.video);

  render::Instance instance;
  render::InstanceOptions instance_options;
  instance_options.validate = o.validate;
  if (render::Status s = render::createInstance(instance, instance_options); !s) {
    throw CommandError(s.code == render::Status::no_device ? kExitNoDevice : kExitFailure, s.message);
  }
  render::Device device;
  render::DeviceOptions device_options;
  device_options.select = o.device;
  if (render::Status s = render::createDevice(device, instance, device_options); !s) {
    render::destroyInstance(instance);
    throw CommandError(s.code == render::Status::bad_request ? kExitUsage
                       : s.code == render::Status::no_device ? kExitNoDevice : kExitFailure,
                       s.message);
  }
  render::RendererOptions renderer_options;
  renderer_options.width = o.width;
  renderer_options.height = o.height;
  renderer_options.skinning = skinning == "dqs" ? SkinningMethod::dqs : SkinningMethod::lbs;
  if (o.quality == "final") {
    renderer_options.msaa = 4;
    renderer_options.shadow_map_size = 4096;
    renderer_options.soft_shadows = 1;
  }
  render::SceneRenderer renderer;
  if (render::Status s = render::createSceneRenderer(renderer, device, renderer_options); !s) {
    render::destroyDevice(device);
    render::destroyInstance(instance);
    throw CommandError(kExitFailure, s.message);
  }
  render::Offscreen offscreen;
  render::createOffscreen(offscreen, device);

  const float aspect = static_cast<float>(o.width) / static_cast<float>(o.height);
  const int total = static_cast<int>(last - first + 1);  // <= the performance's frames
  std::string write_error;
  const auto start = std::chrono::steady_clock::now();
  {
    PngWriter writer(png_workers);
    render::CameraFollow follow;  // --camera follow
    std::vector<uint8_t> rgba;
    for (int64_t frame = first; frame <= last; ++frame) {
      render::SceneFrame scene = source->frame(static_cast<double>(frame) / fps, aspect);
      if (o.camera_yaw_deg) scene.camera.yaw = deg_to_rad(*o.camera_yaw_deg);
      if (o.camera_pitch_deg) scene.camera.pitch = deg_to_rad(*o.camera_pitch_deg);
      if (o.camera_distance) scene.camera.distance = *o.camera_distance;
      if (o.camera_target) scene.camera.target = *o.camera_target;
      if (o.camera_follow) {
        follow.step(scene.camera, render::frame_performer(scene.joint_model, scene.lion_head, scene.camera, aspect),
                    static_cast<float>(1.0 / fps), true);
      }
      render::renderFrame(offscreen, device, renderer, scene, &rgba);
      char name[32];
      std::snprintf(name, sizeof(name), "frame_%05lld.png", static_cast<long long>(frame));
      writer.push((std::filesystem::path(o.out_dir) / name).string(), renderer.width, renderer.height, std::move(rgba));
      rgba = {};
      if (o.progress) progress_bar(static_cast<int>(frame - first + 1), total);
    }
    write_error = writer.finish();
  }
  if (stats) {
    stats->frames = total;
    stats->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    stats->device = device.info.name;
  }

  render::destroyOffscreen(offscreen, device);
  render::destroySceneRenderer(renderer, device);
  render::destroyDevice(device);
  const bool validated = instance.validation;
  render::destroyInstance(instance);
  if (!write_error.empty()) throw CommandError(kExitFailure, "render: " + write_error);
  if (validated && render::validation_counts().errors > 0) {
    throw CommandError(kExitFailure, "render: " + std::to_string(render::validation_counts().errors) +
                                         " Vulkan validation errors (printed above)");
  }

  if (!o.video.empty()) {
    if (!find_program("ffmpeg")) {
      throw CommandError(kExitFailure, "render: --video needs the ffmpeg command (apt install ffmpeg); the PNG frames are in " + o.out_dir);
    }
    // An argument vector, never a shell: no character of a path is interpreted. "file:"
    // keeps ffmpeg from reading a name like "pipe:x" or "-y" as anything but a file.
    std::vector<std::string> argv = {
        "ffmpeg", "-nostdin", "-y", "-loglevel", "error", "-framerate", std::to_string(fps),
        "-start_number", std::to_string(first), "-i", (std::filesystem::path(o.out_dir) / "frame_%05d.png").string()};
    // The drum the performance names, cut to the rendered frames (app/video_audio.h).
    const VideoAudio drum = video_audio(source->performance(), o.file);
    if (!drum.warning.empty()) std::fprintf(stderr, "%s\n", drum.warning.c_str());
    for (std::string& a : audio_input_args(drum, static_cast<double>(first) / fps, total / fps)) argv.push_back(std::move(a));
    // With sound the output's length (-t, set there) limits the frames: ffmpeg's
    // -frames:v would also cut the audio at its first packets.
    const std::vector<std::string> audio_out = audio_output_args(drum, total / fps);
    if (audio_out.empty()) {
      argv.push_back("-frames:v");
      argv.push_back(std::to_string(total));
    }
    for (const std::string& a : audio_out) argv.push_back(a);
    for (const char* a : {"-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2"}) argv.push_back(a);
    video.encode(std::move(argv));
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
                     "or follow: the camera follows the performer (smoothed), framing it to about half the image");
      sub.add_option("--quality", p->options.quality,
                     "draft (default: fast) or final (4096 shadow map with filtered edges, 4x MSAA)")
          ->check(CLI::IsMember({"draft", "final"}));
      sub.add_option("--video", p->options.video, "Also encode this MP4 with ffmpeg")->check(non_empty("--video FILE"));
      sub.add_flag("--validate", p->options.validate, "Enable the Vulkan validation layers");
      sub.add_option("--device", p->options.device, "Vulkan device index or name substring (see meihua devices)");
      return [p] {
        RenderOptions o = p->options;
        if (!p->frames.empty()) parse_frame_range(p->frames, o.first_frame, o.last_frame);
        if (!p->size.empty()) parse_image_size(p->size, o.width, o.height);
        if (p->camera == "follow") {
          o.camera_follow = true;
        } else if (!p->camera.empty()) {
          float y = 0, pt = 0, d = 0, tx = 0, ty = 0, tz = 0;
          char extra = 0;
          const int n = std::sscanf(p->camera.c_str(), "%f,%f,%f,%f,%f,%f%c", &y, &pt, &d, &tx, &ty, &tz, &extra);
          if ((n != 3 && n != 6) || !std::isfinite(y) || !std::isfinite(pt) || !(d > 0.0f) || !std::isfinite(d) ||
              std::abs(pt) >= 89.0f || (n == 6 && !(std::isfinite(tx) && std::isfinite(ty) && std::isfinite(tz)))) {
            throw CommandError(kExitUsage, "render: --camera '" + p->camera +
                                               "' is not yaw,pitch,distance[,x,y,z] (degrees, degrees in (-89, 89), metres > 0, "
                                               "the orbited point in metres)");
          }
          o.camera_yaw_deg = y;
          o.camera_pitch_deg = pt;
          o.camera_distance = d;
          if (n == 6) o.camera_target = glm::vec3(tx, ty, tz);
        }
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
