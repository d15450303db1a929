// render/gpu_skinning: the compute skinning pass against the CPU reference
// (core/anim/skinning.h), LBS and DQS, exact and packed layouts, on the active device
// (lavapipe here) with the validation layers on: random poses, and the demo performance
// sampled at several times on the meshes the renderer draws.
#include "render/gpu_layout.h"
#include "render/gpu_skinning.h"
#include "render/vk_test_env.h"

#include "core/choreography/demo_performance.h"
#include "core/mesh/mesh.h"
#include "core/anim/sampler.h"
#include "core/anim/skinning.h"

#include <glm/gtc/quaternion.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>

namespace meihua::render {
namespace {

using testing::VulkanFixture;

// A pose with every joint turned by up to `amount` radians about a random axis and the
// root placed on a pole top: FK world matrices.
std::vector<glm::mat4> random_pose(const Skeleton& skeleton, uint32_t seed, float amount) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Transform> local = bind_pose(skeleton);
  for (auto& t : local) {
    glm::vec3 axis(u(rng), u(rng), u(rng));
    if (glm::length(axis) < 1e-3f) axis = {0, 1, 0};
    t.rotation = glm::angleAxis(amount * u(rng), glm::normalize(axis));
  }
  local[0].translation = {1.5f * u(rng), 2.3f, 1.0f * u(rng)};
  local[0].rotation = glm::angleAxis(3.0f * u(rng), glm::vec3(0, 1, 0)) * local[0].rotation;
  std::vector<glm::mat4> model(local.size());
  LocalToModelJob fk{skeleton.parents(), local, glm::mat4(1.0f), model};
  EXPECT_TRUE(fk.run());
  return model;
}

std::vector<glm::mat4> palette_of(const Skeleton& skeleton, const std::vector<glm::mat4>& model) {
  std::vector<glm::mat4> palette(model.size());
  SkinningPaletteJob job{model, skeleton.inverse_bind_model(), palette};
  EXPECT_TRUE(job.run());
  return palette;
}

// Runs the pass and copies its output to host memory.
std::vector<uint8_t> run_pass(const Device& device, VkCommandPool pool, SkinningPass& pass, SkinningMethod method) {
  Buffer host;
  createBuffer(host, device, pass.output.size, VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
  submitAndWait(device, pool, [&](VkCommandBuffer cmd) {
    recordSkinning(pass, cmd, method);
    VkBufferCopy region{0, 0, pass.output.size};
    vkCmdCopyBuffer(cmd, pass.output.buffer, host.buffer, 1, &region);
    VkBufferMemoryBarrier b = bufferBarrier(host.buffer, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT);
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &b, 0, nullptr);
  });
  std::vector<uint8_t> bytes(pass.output.size);
  std::memcpy(bytes.data(), host.data, bytes.size());
  destroyBuffer(host, device);
  return bytes;
}

struct CpuResult {
  std::vector<glm::vec3> positions, normals;
};

CpuResult cpu_skin(const SkinnedMesh& mesh, const std::vector<glm::mat4>& palette, SkinningMethod method,
                   std::span<const glm::vec4> weights) {
  CpuResult r{std::vector<glm::vec3>(mesh.vertex_count()), std::vector<glm::vec3>(mesh.vertex_count())};
  SkinningJob job;
  job.method = method;
  job.path = meihua::SkinningPath::scalar;
  job.palette = palette;
  job.positions = mesh.positions;
  job.normals = mesh.normals;
  job.joints = mesh.joints;
  job.weights = weights;
  job.out_positions = r.positions;
  job.out_normals = r.normals;
  EXPECT_TRUE(job.run());
  return r;
}

// The packed path's normal against the CPU: LBS writes the blended 3x3 times the bind
// normal, NOT normalised (the draw normalises), DQS the unit normal. So the expected
// vector is the CPU reference's unit normal times the length of the blended 3x3 times n
// (1 for DQS), and each unpacked component is within 0.5/511 (10-bit rounding) plus
// float rounding of it. The direction then agrees with the CPU reference's normal to
// within 2 * |error| / length, checked too (the comparison the draw sees).
constexpr float kPackedNormalComponent = 0.5f / 511.0f + 1e-5f;
struct NormalErrors {
  float component = 0.0f;         // max |unpacked - expected| over components
  float direction_excess = 0.0f;  // max (|dir(gpu) - cpu normal| - per-vertex bound); <= 0 passes
};
NormalErrors packed_normal_errors(const SkinnedMesh& mesh, const std::vector<glm::mat4>& palette, SkinningMethod method,
                                  std::span<const glm::vec4> weights, const CpuResult& cpu, const gpu::DrawVertex* out) {
  NormalErrors e{0.0f, -1.0f};
  for (size_t i = 0; i < mesh.vertex_count(); ++i) {
    float length = 1.0f;
    if (method == SkinningMethod::lbs) {
      glm::mat3 m(0.0f);
      for (int k = 0; k < 4; ++k) m += weights[i][k] * glm::mat3(palette[mesh.joints[i][k]]);
      length = glm::length(m * mesh.normals[i]);
    }
    const glm::vec3 expected = glm::clamp(cpu.normals[i] * length, glm::vec3(-1.0f), glm::vec3(1.0f));
    const glm::vec3 got = gpu::unpack_snorm10(out[i].normal);
    const glm::vec3 d = glm::abs(got - expected);
    e.component = std::max({e.component, d.x, d.y, d.z});
    const float bound = 2.0f * std::sqrt(3.0f) * kPackedNormalComponent / std::max(length, 1e-3f);
    const float got_length = glm::length(got);
    const float dir = got_length > 0.0f ? glm::length(got / got_length - cpu.normals[i]) : 2.0f;
    e.direction_excess = std::max(e.direction_excess, dir - bound);
  }
  return e;
}

const char* name(SkinningMethod m) { return m == SkinningMethod::lbs ? "lbs" : "dqs"; }

// The demo performance at several times: the start, mid-way through the first foot move
// (a step), the middle of the first jump's flight, the middle of the last jump's flight
// and 90% of the way through (late).
struct DemoPose {
  std::string label;
  double time = 0.0;
  std::vector<glm::mat4> palette;
};
std::vector<DemoPose> demo_poses(const Skeleton& skeleton) {
  const Performance performance = make_demo_performance();
  const double duration = performance.timeline.duration();
  EXPECT_GT(duration, 10.0);
  std::vector<DemoPose> poses;
  poses.push_back({"start", 0.0, {}});
  const auto& foot = performance.timeline.track(TrackId::left_foot).keys;
  for (size_t k = 0; k + 1 < foot.size(); ++k) {
    if (glm::length(foot[k + 1].position - foot[k].position) > 0.05f) {
      poses.push_back({"step", 0.5 * (foot[k].time + foot[k + 1].time), {}});
      break;
    }
  }
  EXPECT_EQ(poses.size(), 2u) << "the demo's left foot never moves";
  const auto& jumps = performance.timeline.jumps;
  EXPECT_GE(jumps.size(), 2u);
  if (!jumps.empty()) {
    poses.push_back({"first jump, mid-flight", 0.5 * (jumps.front().takeoff + jumps.front().landing), {}});
    poses.push_back({"last jump, mid-flight", 0.5 * (jumps.back().takeoff + jumps.back().landing), {}});
  }
  poses.push_back({"late", 0.9 * duration, {}});
  for (DemoPose& p : poses) {
    PoseSample sample;
    EXPECT_TRUE(sample_pose(performance, skeleton, p.time, sample)) << p.label;
    p.palette = palette_of(skeleton, std::vector<glm::mat4>(sample.model.begin(), sample.model.end()));
    p.label += " (t = " + std::to_string(p.time) + " s)";
  }
  // The poses differ (else a broken sampler would make this test trivially pass).
  for (size_t a = 1; a < poses.size(); ++a) {
    EXPECT_GT(glm::length(glm::vec3(poses[a].palette[0][3]) - glm::vec3(poses[a - 1].palette[0][3])) +
                  glm::length(glm::vec3(poses[a].palette[kJointCount - 1][3]) -
                              glm::vec3(poses[a - 1].palette[kJointCount - 1][3])),
              1e-3f)
        << poses[a].label;
  }
  return poses;
}

// The performer meshes the renderer draws: its CPU-device level of detail (segments 16,
// 24 rings a metre: createSceneRenderer on lavapipe) and the default MeshDetail.
std::vector<std::pair<std::string, SkinnedMesh>> demo_meshes(const Skeleton& skeleton) {
  MeshDetail cpu_lod;
  cpu_lod.segments = 16;
  cpu_lod.rings_per_metre = 24;
  std::vector<std::pair<std::string, SkinnedMesh>> meshes;
  meshes.emplace_back("renderer CPU detail (16, 24)", build_performer_mesh(skeleton, cpu_lod));
  meshes.emplace_back("default detail", build_performer_mesh(skeleton));
  return meshes;
}

struct GpuSkinning : VulkanFixture {
  Skeleton skeleton;
  SkinnedMesh mesh;
  VkCommandPool pool = VK_NULL_HANDLE;

  void SetUp() override {
    VulkanFixture::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    mesh = build_performer_mesh(skeleton);
    ASSERT_GT(mesh.vertex_count(), 1000u);
    pool = createCommandPool(device);
  }
  void TearDown() override {
    if (pool) vkDestroyCommandPool(device.device, pool, nullptr);
    VulkanFixture::TearDown();
  }

  // Every case of the demo checks: the renderer's and the default mesh, LBS and DQS, each
  // sampled pose; check(mesh, method, pose, output bytes) holds the expectations.
  template <typename Check>
  void for_each_demo_case(GpuSkinLayout layout, Check check) {
    const auto poses = demo_poses(skeleton);
    for (const auto& [mesh_label, demo_mesh] : demo_meshes(skeleton)) {
      SkinningPass pass;
      createSkinningPass(pass, device, pool, layout, demo_mesh);
      for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
        for (const DemoPose& pose : poses) {
          SCOPED_TRACE(mesh_label + ", " + name(method) + ", " + pose.label);
          setSkinningPalette(pass, pose.palette);
          check(demo_mesh, method, pose, run_pass(device, pool, pass, method));
        }
      }
      destroySkinningPass(pass, device);
    }
  }
};

TEST(GpuSkinningLayout, QuantizedWeightsSumTo255AndKeepOrder) {
  for (const glm::vec4& w : {glm::vec4(1, 0, 0, 0), glm::vec4(0.5f, 0.5f, 0, 0), glm::vec4(0.334f, 0.333f, 0.333f, 0),
                             glm::vec4(0.97f, 0.01f, 0.01f, 0.01f), glm::vec4(0.25f)}) {
    const glm::u8vec4 q = quantize_weights(w);
    EXPECT_EQ(int(q.x) + q.y + q.z + q.w, 255);
    // Rounding moves each by <= 0.5/255; the remainder (<= 2/255) goes to the largest.
    for (int k = 0; k < 4; ++k) EXPECT_NEAR(q[k] / 255.0f, w[k], 2.0f / 255.0f + 1e-6f);
    EXPECT_GE(q.x, q.w);
  }
}

TEST(GpuSkinningLayout, DualQuaternionOfARigidMatrixMovesPointsLikeIt) {
  const glm::mat4 m = glm::translate(glm::mat4(1.0f), glm::vec3(1, -2, 3)) *
                      glm::mat4_cast(glm::angleAxis(1.1f, glm::normalize(glm::vec3(1, 2, 3))));
  glm::vec4 real, dual;
  dual_quaternion(m, real, dual);
  const glm::quat q(real.w, real.x, real.y, real.z);
  const glm::quat d(dual.w, dual.x, dual.y, dual.z);
  const glm::quat t = 2.0f * d * glm::conjugate(q);
  const glm::vec3 p(0.3f, 0.7f, -0.2f);
  const glm::vec3 expected = glm::vec3(m * glm::vec4(p, 1.0f));
  const glm::vec3 got = q * p + glm::vec3(t.x, t.y, t.z);
  EXPECT_NEAR(glm::length(got - expected), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::length(real), 1.0f, 1e-6f);
}

TEST(GpuSkinningLayout, PackedNormalRoundTrip) {
  for (const glm::vec3& n : {glm::vec3(1, 0, 0), glm::vec3(0, -1, 0), glm::normalize(glm::vec3(1, -2, 3))}) {
    EXPECT_LT(glm::length(gpu::unpack_snorm10(gpu::pack_snorm10(n)) - n), 2.0f / 511.0f);
  }
}

TEST_F(GpuSkinning, ExactPathMatchesCpuReferenceTo1e5) {
  SkinningPass pass;
  createSkinningPass(pass, device, pool, GpuSkinLayout::exact, mesh);
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    for (uint32_t seed : {1u, 2u, 3u, 4u}) {
      const auto palette = palette_of(skeleton, random_pose(skeleton, seed, seed == 1 ? 0.0f : 0.9f));
      setSkinningPalette(pass, palette);
      const auto bytes = run_pass(device, pool, pass, method);
      const auto* gpu_out = reinterpret_cast<const gpu::SkinnedVertexExact*>(bytes.data());
      const CpuResult cpu = cpu_skin(mesh, palette, method, mesh.weights);
      float max_p = 0.0f, max_n = 0.0f;
      for (size_t i = 0; i < mesh.vertex_count(); ++i) {
        max_p = std::max(max_p, glm::length(glm::vec3(gpu_out[i].position) - cpu.positions[i]));
        max_n = std::max(max_n, glm::length(glm::vec3(gpu_out[i].normal) - cpu.normals[i]));
      }
      EXPECT_LT(max_p, 1e-5f) << (method == SkinningMethod::lbs ? "lbs" : "dqs") << " pose " << seed;
      EXPECT_LT(max_n, 1e-5f) << (method == SkinningMethod::lbs ? "lbs" : "dqs") << " pose " << seed;
    }
  }
  destroySkinningPass(pass, device);
}

TEST_F(GpuSkinning, PackedPathMatchesCpuReferenceWithItsQuantizedWeights) {
  std::vector<glm::vec4> weights(mesh.vertex_count());
  for (size_t i = 0; i < weights.size(); ++i) weights[i] = quantized_weights(mesh.weights[i]);
  SkinningPass pass;
  createSkinningPass(pass, device, pool, GpuSkinLayout::packed, mesh);
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    for (uint32_t seed : {5u, 6u, 7u}) {
      const auto palette = palette_of(skeleton, random_pose(skeleton, seed, 0.9f));
      setSkinningPalette(pass, palette);
      const auto bytes = run_pass(device, pool, pass, method);
      const auto* gpu_out = reinterpret_cast<const gpu::DrawVertex*>(bytes.data());
      const CpuResult cpu = cpu_skin(mesh, palette, method, weights);
      float max_p = 0.0f;
      for (size_t i = 0; i < mesh.vertex_count(); ++i) {
        max_p = std::max(max_p, glm::length(gpu_out[i].position - cpu.positions[i]));
      }
      const NormalErrors ne = packed_normal_errors(mesh, palette, method, weights, cpu, gpu_out);
      EXPECT_LT(max_p, 1e-5f) << name(method) << " pose " << seed;
      EXPECT_LT(ne.component, kPackedNormalComponent) << name(method) << " pose " << seed;
      EXPECT_LE(ne.direction_excess, 0.0f) << name(method) << " pose " << seed;
    }
  }
  destroySkinningPass(pass, device);
}

TEST_F(GpuSkinning, DemoPerformanceExactPathMatchesCpuReferenceTo1e5) {
  for_each_demo_case(GpuSkinLayout::exact, [](const SkinnedMesh& demo_mesh, SkinningMethod method, const DemoPose& pose,
                                               const std::vector<uint8_t>& bytes) {
    const auto* gpu_out = reinterpret_cast<const gpu::SkinnedVertexExact*>(bytes.data());
    const CpuResult cpu = cpu_skin(demo_mesh, pose.palette, method, demo_mesh.weights);
    float max_p = 0.0f, max_n = 0.0f;
    for (size_t i = 0; i < demo_mesh.vertex_count(); ++i) {
      max_p = std::max(max_p, glm::length(glm::vec3(gpu_out[i].position) - cpu.positions[i]));
      max_n = std::max(max_n, glm::length(glm::vec3(gpu_out[i].normal) - cpu.normals[i]));
    }
    EXPECT_LT(max_p, 1e-5f);
    EXPECT_LT(max_n, 1e-5f);
  });
}

TEST_F(GpuSkinning, DemoPerformancePackedPathMatchesCpuReferenceWithItsQuantizedWeights) {
  for_each_demo_case(GpuSkinLayout::packed, [](const SkinnedMesh& demo_mesh, SkinningMethod method, const DemoPose& pose,
                                                const std::vector<uint8_t>& bytes) {
    std::vector<glm::vec4> weights(demo_mesh.vertex_count());
    for (size_t i = 0; i < weights.size(); ++i) weights[i] = quantized_weights(demo_mesh.weights[i]);
    const auto* gpu_out = reinterpret_cast<const gpu::DrawVertex*>(bytes.data());
    const CpuResult cpu = cpu_skin(demo_mesh, pose.palette, method, weights);
    float max_p = 0.0f;
    for (size_t i = 0; i < demo_mesh.vertex_count(); ++i) {
      max_p = std::max(max_p, glm::length(gpu_out[i].position - cpu.positions[i]));
    }
    const NormalErrors ne = packed_normal_errors(demo_mesh, pose.palette, method, weights, cpu, gpu_out);
    EXPECT_LT(max_p, 1e-5f);
    EXPECT_LT(ne.component, kPackedNormalComponent);
    EXPECT_LE(ne.direction_excess, 0.0f);
  });
}

// The storage-buffer read of the vertices (for meshes past maxTexelBufferElements / 2)
// gives the same bits as the texel read.
TEST_F(GpuSkinning, PackedStorageBufferInputGivesTheSameOutputAsTexelInput) {
  const auto poses = demo_poses(skeleton);
  SkinningPass texel, storage;
  createSkinningPass(texel, device, pool, GpuSkinLayout::packed, mesh);
  createSkinningPass(storage, device, pool, GpuSkinLayout::packed, mesh, kJointCount, false);
  EXPECT_EQ(texel.texel_input, 2 * mesh.vertex_count() <= device.properties.limits.maxTexelBufferElements);
  EXPECT_FALSE(storage.texel_input);
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    for (const DemoPose& pose : {poses[1], poses[2]}) {
      setSkinningPalette(texel, pose.palette);
      setSkinningPalette(storage, pose.palette);
      const auto a = run_pass(device, pool, texel, method);
      const auto b = run_pass(device, pool, storage, method);
      ASSERT_EQ(a.size(), b.size());
      EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size()), 0) << name(method) << ", " << pose.label;
    }
  }
  destroySkinningPass(storage, device);
  destroySkinningPass(texel, device);
}

TEST_F(GpuSkinning, BindPaletteGivesTheBindPose) {
  SkinningPass pass;
  createSkinningPass(pass, device, pool, GpuSkinLayout::exact, mesh);
  const auto bytes = run_pass(device, pool, pass, SkinningMethod::lbs);  // identity palette
  const auto* out = reinterpret_cast<const gpu::SkinnedVertexExact*>(bytes.data());
  for (size_t i = 0; i < mesh.vertex_count(); i += 97) {
    EXPECT_NEAR(glm::length(glm::vec3(out[i].position) - mesh.positions[i]), 0.0f, 1e-6f);
  }
  destroySkinningPass(pass, device);
}

}  // namespace
}  // namespace meihua::render
