// `meihua bench` section "render": the Vulkan backend on the active device.
//   device                    the device's name
//   gpu_skin_verts_per_s      packed LBS compute skinning of a ~1 M-vertex performer mesh,
//                             from GPU timestamps around the dispatch (median of runs,
//                             after warm-up runs that JIT the shader on lavapipe)
//   gpu_skin_exact_verts_per_s  the exact (float) path, same mesh
//   gpu_skin_cpu_ns_per_vertex  CPU time of all the process's threads (lavapipe's workers
//                             included) per vertex of the packed pass: on a shared machine
//                             other processes stretch the wall (timestamp) time, not
//                             this; on an idle 2-core machine the wall-time rate is about
//                             2e9 / this (both workers busy)
//   memcpy_gb_per_s           host memcpy of 64 MiB blocks in the same run (bytes copied/s)
//   skin_bandwidth_fraction   (bytes the packed pass reads + writes per second) /
//                             (2 x memcpy bytes/s): 1.0 would be memory-bound
//   frame_ms_median/_p95      the demo at 1280x720 offscreen, shadows on, no readback
//                             (wall time of update + record + submit + wait)
//   frame_cpu_ms              CPU time of all threads per frame, mean (on lavapipe: how
//                             much of the cores a frame takes; ~2x the wall time on 2 cores)
//   render_png_fps            `meihua render` of demo frames at 640x360 to PNG files
//                             (frame loop wall time, PNG encoding on worker threads)
#include "app/command.h"

#if MEIHUA_HAS_RENDER
#include "app/render_command.h"
#include "perf/fixtures.h"
#include "perf/gpu_timer.h"
#include "perf/timing.h"
#include "render/performance_scene.h"
#include "render/gpu_layout.h"
#include "render/gpu_skinning.h"
#include "render/offscreen.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <vector>

namespace meihua::app {
namespace {

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return 0.0;
  return v[std::min(v.size() - 1, static_cast<size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

double memcpy_bytes_per_s(int reps) {
  const size_t n = size_t(64) << 20;
  std::vector<uint8_t> a(n, 1), b(n, 2);
  std::vector<double> rates;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    std::memcpy(b.data(), a.data(), n);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    a[static_cast<size_t>(r)] = b[n - 1 - static_cast<size_t>(r)];  // keep the copies observable
    rates.push_back(static_cast<double>(n) / s);
  }
  return bench::median(rates);
}

void bench_render(nlohmann::json& report, const BenchOptions& options) {
  render::Instance instance;
  render::InstanceOptions io;
  io.validate = false;
  if (render::Status s = render::createInstance(instance, io); !s) {
    report["render_error"] = s.message;
    return;
  }
  render::Device device;
  if (render::Status s = render::createDevice(device, instance); !s) {
    render::destroyInstance(instance);
    report["render_error"] = s.message;
    return;
  }
  report["device"] = device.info.name;
  const int reps = options.quick ? 3 : 9;

  // Skinning at ~1 M vertices.
  {
    const Skeleton skeleton;
    const SkinnedMesh mesh = bench::gpu_skinning_mesh(skeleton);
    const std::vector<glm::mat4> palette = bench::demo_jump_palette(skeleton);
    bench::GpuTimer timer;
    bench::createGpuTimer(timer, device);
    // Median GPU seconds of one dispatch; *cpu_s: the process's CPU seconds per dispatch.
    auto time_path = [&](render::GpuSkinLayout layout, int warmup, int runs, double* cpu_s) {
      render::SkinningPass pass;
      render::createSkinningPass(pass, device, timer.pool, layout, mesh);
      render::setSkinningPalette(pass, palette);
      const auto record = [&](VkCommandBuffer cmd) { render::recordSkinning(pass, cmd, SkinningMethod::lbs); };
      for (int r = 0; r < warmup; ++r) bench::timeCommands(timer, device, record);  // JIT
      std::vector<double> seconds;
      const double cpu0 = bench::process_seconds();
      for (int r = 0; r < runs; ++r) seconds.push_back(bench::timeCommands(timer, device, record));
      *cpu_s = (bench::process_seconds() - cpu0) / runs;
      render::destroySkinningPass(pass, device);
      return bench::median(std::move(seconds));
    };
    double packed_cpu_s = 0.0, exact_cpu_s = 0.0;
    const double packed_s = time_path(render::GpuSkinLayout::packed, 3, reps, &packed_cpu_s);
    const double exact_s = time_path(render::GpuSkinLayout::exact, 2, options.quick ? 2 : 5, &exact_cpu_s);
    bench::destroyGpuTimer(timer, device);

    const double n = static_cast<double>(mesh.vertex_count());
    const double memcpy_rate = memcpy_bytes_per_s(options.quick ? 5 : 15);
    const double bytes_per_vertex = sizeof(gpu::SkinVertexPacked) + sizeof(gpu::DrawVertex);
    report["gpu_skin_vertices"] = n;
    report["gpu_skin_verts_per_s"] = packed_s > 0 ? n / packed_s : 0.0;
    report["gpu_skin_exact_verts_per_s"] = exact_s > 0 ? n / exact_s : 0.0;
    report["gpu_skin_cpu_ns_per_vertex"] = n > 0 ? packed_cpu_s * 1e9 / n : 0.0;
    report["memcpy_gb_per_s"] = memcpy_rate * 1e-9;
    report["skin_bandwidth_fraction"] = packed_s > 0 ? (n * bytes_per_vertex / packed_s) / (2.0 * memcpy_rate) : 0.0;
  }

  // Demo frames at 1280x720, shadows on.
  {
    render::RendererOptions ro;
    ro.width = 1280;
    ro.height = 720;
    render::SceneRenderer renderer;
    if (render::Status s = render::createSceneRenderer(renderer, device, ro); s) {
      render::Offscreen offscreen;
      render::createOffscreen(offscreen, device);
      const render::PerformanceScene source;
      const int frames = options.quick ? 20 : 150;
      std::vector<double> ms;
      double cpu_start = 0.0;
      for (int i = 0; i < frames + 5; ++i) {
        if (i == 5) cpu_start = bench::process_seconds();
        const double t = std::fmod(i / 30.0, std::max(source.duration(), 1e-3));
        const render::SceneFrame frame = source.frame(t, 1280.0f / 720.0f);
        const auto t0 = std::chrono::steady_clock::now();
        render::renderFrame(offscreen, device, renderer, frame, nullptr);
        if (i >= 5) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      }
      report["frame_cpu_ms"] = (bench::process_seconds() - cpu_start) * 1e3 / frames;
      report["frame_ms_median"] = bench::median(ms);
      report["frame_ms_p95"] = percentile(ms, 0.95);
      report["frame_triangles"] = static_cast<double>(renderer.performer_triangles + renderer.lion_triangles +
                                                      renderer.stage.index_count / 3);
      render::destroyOffscreen(offscreen, device);
      render::destroySceneRenderer(renderer, device);
    }
  }
  render::destroyDevice(device);
  render::destroyInstance(instance);

  // Headless PNG throughput at 640x360 (its own device, as `meihua render` has).
  {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "meihua-bench-render";
    RenderOptions ro;
    ro.out_dir = dir.string();
    ro.width = 640;
    ro.height = 360;
    ro.first_frame = 0;
    ro.last_frame = options.quick ? 14 : 59;
    ro.progress = false;
    RenderStats stats;
    try {
      render_to_directory(ro, &stats);
      report["render_png_fps"] = stats.seconds > 0 ? stats.frames / stats.seconds : 0.0;
    } catch (const std::exception& e) {
      report["render_error"] = e.what();
    }
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
}

const bool registered = register_bench("render", bench_render, 60);

}  // namespace
}  // namespace meihua::app
#endif
