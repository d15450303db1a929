// GPU compute skinning speed on the active Vulkan device (lavapipe here), for A/B work on
// the skinning shaders: the ~1 M-vertex performer mesh of `meihua bench` (gpu_skin_*),
// posed at the middle of the demo's first jump. Times are GPU timestamps around one
// recordSkinning (manual time, after warm-up dispatches that JIT the pipeline);
// items_per_second is vertices per second. Variants: packed LBS/DQS with the vertices read
// through the texel view (what the renderer uses) or as a storage buffer (the fallback for
// meshes past maxTexelBufferElements / 2), and the exact (float) path.
// Validation layers are off (as in `meihua bench`).
#include "core/demo_performance.h"
#include "core/mesh.h"
#include "core/sampler.h"
#include "core/skinning.h"
#include "render/device.h"
#include "render/gpu_skinning.h"
#include "render/resources.h"
#include "render/vk_check.h"

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

namespace {

using namespace meihua;

struct Context {
  render::Instance instance;
  render::Device device;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkQueryPool queries = VK_NULL_HANDLE;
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
    pool = render::createCommandPool(device);
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = 2;
    VK_CHECK(vkCreateQueryPool(device.device, &q, nullptr, &queries));

    const Skeleton skeleton;
    mesh = build_performer_mesh(skeleton, performer_detail_for_vertices(skeleton, 1000000));
    const Performance performance = make_demo_performance();
    PoseSample pose;
    SamplePoseJob job;
    job.performance = &performance;
    job.skeleton = &skeleton;
    const auto& jumps = performance.timeline.jumps;
    job.time = jumps.empty() ? 0.5 * performance.timeline.duration() : 0.5 * (jumps[0].takeoff + jumps[0].landing);
    job.output = &pose;
    if (!job.run()) {
      error = "sampling the demo performance failed";
      return;
    }
    palette.resize(kJointCount);
    SkinningPaletteJob palette_job{pose.model, skeleton.inverse_bind_model(), palette};
    if (!palette_job.run()) error = "the skinning palette job failed";
  }
  ~Context() {
    if (queries) vkDestroyQueryPool(device.device, queries, nullptr);
    if (pool) vkDestroyCommandPool(device.device, pool, nullptr);
    if (device.device) render::destroyDevice(device);
    if (instance.instance) render::destroyInstance(instance);
  }

  // GPU seconds of one dispatch (and its barriers).
  double time_once(const render::SkinningPass& pass, SkinningMethod method) {
    render::submitAndWait(device, pool, [&](VkCommandBuffer cmd) {
      vkCmdResetQueryPool(cmd, queries, 0, 2);
      vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries, 0);
      render::recordSkinning(pass, cmd, method);
      vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries, 1);
    });
    uint64_t t[2] = {0, 0};
    VK_CHECK(vkGetQueryPoolResults(device.device, queries, 0, 2, sizeof(t), t, sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    return static_cast<double>(t[1] - t[0]) * device.properties.limits.timestampPeriod * 1e-9;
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
  render::createSkinningPass(pass, c.device, c.pool, layout, c.mesh, kJointCount, texel_input);
  render::setSkinningPalette(pass, c.palette);
  for (int i = 0; i < 3; ++i) c.time_once(pass, method);  // JIT
  for (auto _ : state) state.SetIterationTime(c.time_once(pass, method));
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
