// meihua render: GPU skinning of the performer with a compute shader (LBS or DQS).
//
// Two paths over the same mesh:
// - exact:  float inputs (SkinVertexExact), mat4 palette and dual quaternions in storage
//           buffers, float output (SkinnedVertexExact). Agrees with the CPU reference
//           (core/anim/skinning.h) to 1e-5; used by the tests.
// - packed: SkinVertexPacked inputs (joints 4x8 bit, weights unorm8 in the .w of two
//           16-byte loads, through a texel view), a 3x4 palette in a texel buffer,
//           DrawVertex output (position + 10-bit normal) that the scene draw reads
//           directly as its vertex buffer. Much faster than the exact path on lavapipe;
//           the renderer uses this path. Its weights are quantised (quantize_weights): the
//           CPU reference run with those weights agrees to 1e-5 in position. Its normal is
//           the CPU reference's direction to 10-bit precision; for LBS it is not
//           normalised (the blended 3x3 times the normal, as the draw normalises anyway),
//           for DQS it is unit. See shared.h, "packed skinning path".
//
// Why the packed layout is the fast one on lavapipe: docs/lavapipe.md; what each choice
// gained or cost, measured A/B: docs/benchmarks.md.

// Usage: createSkinningPass once per mesh; per frame setSkinningPalette (host write, so
// the previous submission that read the palette must have finished), then
// recordSkinning in a command buffer: it dispatches and then makes the output visible to
// vertex input, transfers and shaders (the barrier the draw needs).
#pragma once

#include "core/mesh/mesh.h"
#include "core/anim/skinning.h"
#include "render/resources.h"

#include <glm/gtc/type_precision.hpp>

#include <span>

namespace meihua::render {

enum class GpuSkinLayout { exact, packed };

// Weights as the packed path stores them: unorm8 that sum to exactly 255 (rounded, the
// remainder given to the largest weight). Input: weights >= 0 summing to 1.
glm::u8vec4 quantize_weights(const glm::vec4& weights);
// The float weights the packed path actually blends with (quantize_weights / 255).
glm::vec4 quantized_weights(const glm::vec4& weights);

struct SkinningPass {
  GpuSkinLayout path = GpuSkinLayout::packed;
  uint32_t vertex_count = 0;
  uint32_t joint_count = 0;
  Buffer input;       // SkinVertexExact[] or SkinVertexPacked[]
  Buffer output;      // SkinnedVertexExact[] or DrawVertex[]; STORAGE | VERTEX | TRANSFER_SRC
  Buffer palette;     // exact: mat4[J]; packed: RGBA32F texels, 3J rows + 2J dual-quat halves
  Buffer dual_quats;  // exact only: vec4[2J] (real, dual) per joint
  VkBufferView palette_view = VK_NULL_HANDLE;  // packed only
  VkBufferView input_view = VK_NULL_HANDLE;    // packed only: RGBA32UI view of `input`
  bool texel_input = false;  // packed only: the shader reads `input` through input_view
  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  VkPipeline pipelines[2] = {VK_NULL_HANDLE, VK_NULL_HANDLE};  // indexed by SkinningMethod (lbs, dqs)
  VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
};

// The mesh's joint indices must be < joint_count (<= 256 for the packed path). The packed
// path reads the vertices through a texel view when the device's maxTexelBufferElements
// allows (2 per vertex) and allow_texel_input, else as a storage buffer (same results).
void createSkinningPass(SkinningPass& result, const Device& device, VkCommandPool pool, GpuSkinLayout path,
                        const SkinnedMesh& mesh, uint32_t joint_count = kJointCount, bool allow_texel_input = true);
void destroySkinningPass(SkinningPass& pass, const Device& device);

// skin[j] = joint model (world) matrix * inverse bind matrix, size joint_count. Rigid
// matrices (rotation + translation) are required for DQS.
void setSkinningPalette(SkinningPass& pass, std::span<const glm::mat4> skin);

void recordSkinning(const SkinningPass& pass, VkCommandBuffer cmd, SkinningMethod mode);

// Rotation (real) and translation (dual) parts of a rigid matrix as a unit dual
// quaternion, each as (x, y, z, w).
void dual_quaternion(const glm::mat4& m, glm::vec4& real, glm::vec4& dual);

}  // namespace meihua::render
