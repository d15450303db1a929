// GPU compute skinning speed on the active Vulkan device (lavapipe here), for A/B work on
// the skinning shaders: the ~1 M-vertex performer mesh of `meihua bench` (gpu_skin_*),
// posed at the middle of the demo's first jump. Times are GPU timestamps around one
// recordSkinning (manual time, after warm-up dispatches that JIT the pipeline);
// items_per_second is vertices per second. Variants: packed LBS/DQS with the vertices read
// through the texel view (what the renderer uses) or as a storage buffer (the fallback for
// meshes past maxTexelBufferElements / 2), and the exact (float) path.
// Validation layers are off (as in `meihua bench`).
#include "perf/fixtures.h"
#include "perf/gpu_timer.h"
#include "perf/timing.h"
#include "render/device.h"
#include "render/gpu_skinning.h"

#include <benchmark/benchmark.h>

#include <string>
#include <vector>

namespace {

using namespace meihua;

struct Context {
  render::Instance instance;
  render::Device device;
  bench::GpuTimer timer;
  SkinnedMesh mesh;
  std::vector<glm::mat4> palette;
  std::string error;  // set when there is no device

  Context() {
    render::InstanceOptions io;
    io.validate = false;
    if (render::Status s = render::createInstance(instance, io); !s) {
      error = s.message;
      return;
    }
    if (render::Status s = render::createDevice(device, instance); !s) {
      error = s.message;
      return;
    }
    bench::createGpuTimer(timer, device);
    const Skeleton skeleton;
    mesh = bench::gpu_skinning_mesh(skeleton);
    palette = bench::demo_jump_palette(skeleton);
  }
  ~Context() {
    if (device.device) {
      bench::destroyGpuTimer(timer, device);
      render::destroyDevice(device);
    }
    if (instance.instance) render::destroyInstance(instance);
  }
};

Context& context() {
  static Context c;
  return c;
}

void skin(benchmark::State& state, render::GpuSkinLayout layout, SkinningMethod method, bool texel_input) {
  Context& c = context();
  if (!c.error.empty()) {
    state.SkipWithError(c.error.c_str());
    return;
  }
  render::SkinningPass pass;
  render::createSkinningPass(pass, c.device, c.timer.pool, layout, c.mesh, kJointCount, texel_input);
  render::setSkinningPalette(pass, c.palette);
  auto record = [&](VkCommandBuffer cmd) { render::recordSkinning(pass, cmd, method); };
  for (int i = 0; i < 3; ++i) bench::timeCommands(c.timer, c.device, record);  // JIT
  // Also the CPU time of every thread of the process per dispatch (lavapipe's workers
  // included): on a shared machine other processes stretch the GPU (wall) time, not this.
  double cpu = 0.0;
  for (auto _ : state) {
    const double t0 = bench::process_seconds();
    state.SetIterationTime(bench::timeCommands(c.timer, c.device, record));
    cpu += bench::process_seconds() - t0;
  }
  state.counters["cpu_ns_per_vertex"] = cpu * 1e9 / (static_cast<double>(state.iterations()) * static_cast<double>(c.mesh.vertex_count()));
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(c.mesh.vertex_count()));
  state.counters["vertices"] = static_cast<double>(c.mesh.vertex_count());
  render::destroySkinningPass(pass, c.device);
}

using L = render::GpuSkinLayout;
using M = SkinningMethod;
BENCHMARK_CAPTURE(skin, packed_lbs, L::packed, M::lbs, true)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(skin, packed_dqs, L::packed, M::dqs, true)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(skin, packed_lbs_storage_input, L::packed, M::lbs, false)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(skin, packed_dqs_storage_input, L::packed, M::dqs, false)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(skin, exact_lbs, L::exact, M::lbs, true)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(skin, exact_dqs, L::exact, M::dqs, true)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
