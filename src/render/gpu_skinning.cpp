#include "render/gpu_skinning.h"

#include "render/gpu_layout.h"
#include "shaders/skin_exact.comp.h"
#include "shaders/skin_packed.comp.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <vector>

namespace meihua::render {

glm::u8vec4 quantize_weights(const glm::vec4& weights) {
  int q[4];
  int sum = 0;
  for (int k = 0; k < 4; ++k) {
    q[k] = static_cast<int>(std::lround(std::clamp(weights[k], 0.0f, 1.0f) * 255.0f));
    sum += q[k];
  }
  // The remainder goes to the largest weight: the first of equals when adding, the last
  // when taking away, so descending weights stay descending.
  int largest = 0;
  for (int k = 1; k < 4; ++k) {
    if (sum > 255 ? q[k] >= q[largest] : q[k] > q[largest]) largest = k;
  }
  q[largest] = std::clamp(q[largest] + (255 - sum), 0, 255);
  return {q[0], q[1], q[2], q[3]};
}

glm::vec4 quantized_weights(const glm::vec4& weights) { return glm::vec4(quantize_weights(weights)) * (1.0f / 255.0f); }

void dual_quaternion(const glm::mat4& m, glm::vec4& real, glm::vec4& dual) {
  const glm::quat q = glm::normalize(glm::quat_cast(glm::mat3(m)));
  const glm::vec3 t(m[3]);
  const glm::quat d = glm::quat(0.0f, t.x, t.y, t.z) * q * 0.5f;
  real = {q.x, q.y, q.z, q.w};
  dual = {d.x, d.y, d.z, d.w};
}

namespace {

VkDescriptorSetLayoutBinding binding(uint32_t index, VkDescriptorType type) {
  return {index, type, 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
}

}  // namespace

void createSkinningPass(SkinningPass& result, const Device& device, VkCommandPool pool, GpuSkinLayout path,
                        const SkinnedMesh& mesh, uint32_t joint_count, bool allow_texel_input) {
  result = {};
  result.path = path;
  result.vertex_count = static_cast<uint32_t>(mesh.vertex_count());
  result.joint_count = joint_count;
  const size_t n = mesh.vertex_count();
  const VkBufferUsageFlags storage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  const VkBufferUsageFlags output_usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_VERTEX_BUFFER_BIT |
                                          VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  const VkMemoryPropertyFlags host = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;

  if (path == GpuSkinLayout::exact) {
    std::vector<gpu::SkinVertexExact> in(n);
    for (size_t i = 0; i < n; ++i) {
      in[i].position = glm::vec4(mesh.positions[i], 1.0f);
      in[i].normal = glm::vec4(mesh.normals[i], 0.0f);
      in[i].joints = glm::uvec4(mesh.joints[i]);
      in[i].weights = mesh.weights[i];
    }
    createBuffer(result.input, device, std::max<size_t>(1, n) * sizeof(gpu::SkinVertexExact), storage,
                 VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    uploadBuffer(device, pool, result.input, in.data(), in.size() * sizeof(in[0]));
    createBuffer(result.output, device, std::max<size_t>(1, n) * sizeof(gpu::SkinnedVertexExact), output_usage,
                 VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    createBuffer(result.palette, device, joint_count * sizeof(glm::mat4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, host);
    createBuffer(result.dual_quats, device, joint_count * 2 * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, host);
  } else {
    std::vector<gpu::SkinVertexPacked> in(n);
    for (size_t i = 0; i < n; ++i) {
      const glm::u8vec4 j = mesh.joints[i];
      const glm::u8vec4 w = quantize_weights(mesh.weights[i]);
      const glm::vec3& p = mesh.positions[i];
      const glm::vec3& nn = mesh.normals[i];
      in[i].position_joints = {std::bit_cast<uint32_t>(p.x), std::bit_cast<uint32_t>(p.y), std::bit_cast<uint32_t>(p.z),
                               uint32_t(j.x) | uint32_t(j.y) << 8 | uint32_t(j.z) << 16 | uint32_t(j.w) << 24};
      in[i].normal_weights = {std::bit_cast<uint32_t>(nn.x), std::bit_cast<uint32_t>(nn.y), std::bit_cast<uint32_t>(nn.z),
                              uint32_t(w.x) | uint32_t(w.y) << 8 | uint32_t(w.z) << 16 | uint32_t(w.w) << 24};
    }
    createBuffer(result.input, device, std::max<size_t>(1, n) * sizeof(gpu::SkinVertexPacked),
                 storage | VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    uploadBuffer(device, pool, result.input, in.data(), in.size() * sizeof(in[0]));
    createBuffer(result.output, device, std::max<size_t>(1, n) * sizeof(gpu::DrawVertex), output_usage,
                 VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    createBuffer(result.palette, device, joint_count * 5 * sizeof(glm::vec4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, host);
    VkBufferViewCreateInfo view{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
    view.buffer = result.palette.buffer;
    view.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    view.range = VK_WHOLE_SIZE;
    VK_CHECK(vkCreateBufferView(device.device, &view, nullptr, &result.palette_view));
    // The texel view of the vertices (2 texels each). The shader reads through it when it
    // covers the mesh; else the view (clipped to the device limit, so it stays valid) is
    // bound but unused and the shader reads the storage buffer.
    const VkDeviceSize max_texels = device.properties.limits.maxTexelBufferElements;
    const VkDeviceSize texels = 2 * static_cast<VkDeviceSize>(std::max<size_t>(1, n));
    result.texel_input = allow_texel_input && texels <= max_texels;
    view.buffer = result.input.buffer;
    view.format = VK_FORMAT_R32G32B32A32_UINT;
    view.range = std::min(texels, max_texels) * sizeof(glm::uvec4);
    VK_CHECK(vkCreateBufferView(device.device, &view, nullptr, &result.input_view));
  }
  // Start from the identity pose, so a draw before the first palette is the bind pose.
  std::vector<glm::mat4> identity(joint_count, glm::mat4(1.0f));
  setSkinningPalette(result, identity);

  // Indexed by binding number below (writes), so in binding order.
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  bindings.push_back(binding(gpu::kSkinInputBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER));
  bindings.push_back(binding(gpu::kSkinOutputBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER));
  if (path == GpuSkinLayout::exact) {
    bindings.push_back(binding(gpu::kSkinPaletteBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER));
    bindings.push_back(binding(gpu::kSkinDualQuatBinding, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER));
  } else {
    bindings.push_back(binding(gpu::kSkinPaletteBinding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER));
    bindings.push_back(binding(gpu::kSkinVertexTexelBinding, VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER));
  }
  createLayouts(device, bindings, {VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(gpu::SkinPush)}, result.set_layout,
                result.pipeline_layout);

  const std::span<const uint32_t> code = path == GpuSkinLayout::exact
                                             ? std::span<const uint32_t>(spv_skin_exact_comp)
                                             : std::span<const uint32_t>(spv_skin_packed_comp);
  VkShaderModule module = createShaderModule(device, code);
  for (uint32_t method = 0; method < 2; ++method) {
    // The method; (packed only) whether to read the vertices through the texel view.
    const uint32_t constants[2] = {method, result.texel_input ? VK_TRUE : VK_FALSE};
    const VkSpecializationMapEntry entries[2] = {{gpu::kSkinMethodConstant, 0, sizeof(uint32_t)},
                                                 {gpu::kSkinTexelInputConstant, sizeof(uint32_t), sizeof(VkBool32)}};
    const VkSpecializationInfo spec{path == GpuSkinLayout::exact ? 1u : 2u, entries, sizeof(constants), constants};
    VkComputePipelineCreateInfo pipe{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
    pipe.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
    pipe.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
    pipe.stage.module = module;
    pipe.stage.pName = "main";
    pipe.stage.pSpecializationInfo = &spec;
    pipe.layout = result.pipeline_layout;
    VK_CHECK(vkCreateComputePipelines(device.device, VK_NULL_HANDLE, 1, &pipe, nullptr, &result.pipelines[method]));
  }
  destroyHandle(device, module);

  const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 4}, {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 2}};
  createSingleDescriptorSet(device, result.set_layout, sizes, result.descriptor_pool, result.set);

  VkDescriptorBufferInfo infos[4] = {};
  infos[gpu::kSkinInputBinding] = {result.input.buffer, 0, VK_WHOLE_SIZE};
  infos[gpu::kSkinOutputBinding] = {result.output.buffer, 0, VK_WHOLE_SIZE};
  infos[gpu::kSkinPaletteBinding] = {result.palette.buffer, 0, VK_WHOLE_SIZE};
  infos[gpu::kSkinDualQuatBinding] = {result.dual_quats.buffer, 0, VK_WHOLE_SIZE};
  VkWriteDescriptorSet writes[4];
  uint32_t count = 0;
  for (const VkDescriptorSetLayoutBinding& lb : bindings) {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = result.set;
    w.dstBinding = lb.binding;
    w.descriptorCount = 1;
    w.descriptorType = lb.descriptorType;
    if (w.descriptorType == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER) {
      w.pTexelBufferView = lb.binding == gpu::kSkinPaletteBinding ? &result.palette_view : &result.input_view;
    } else {
      w.pBufferInfo = &infos[lb.binding];
    }
    writes[count++] = w;
  }
  vkUpdateDescriptorSets(device.device, count, writes, 0, nullptr);
}

void destroySkinningPass(SkinningPass& pass, const Device& device) {
  destroyHandles(device, pass.descriptor_pool, pass.pipelines[0], pass.pipelines[1], pass.pipeline_layout,
                 pass.set_layout, pass.palette_view, pass.input_view, pass.dual_quats, pass.palette, pass.output,
                 pass.input);
  pass = {};
}

void setSkinningPalette(SkinningPass& pass, std::span<const glm::mat4> skin) {
  const size_t joints = std::min<size_t>(skin.size(), pass.joint_count);
  if (pass.path == GpuSkinLayout::exact) {
    auto* m = static_cast<glm::mat4*>(pass.palette.data);
    auto* dq = static_cast<glm::vec4*>(pass.dual_quats.data);
    for (size_t j = 0; j < joints; ++j) {
      m[j] = skin[j];
      dual_quaternion(skin[j], dq[2 * j], dq[2 * j + 1]);
    }
  } else {
    auto* texels = static_cast<glm::vec4*>(pass.palette.data);
    for (size_t j = 0; j < joints; ++j) {
      const glm::mat4 t = glm::transpose(skin[j]);  // rows of the 3x4 affine part
      texels[3 * j + 0] = t[0];
      texels[3 * j + 1] = t[1];
      texels[3 * j + 2] = t[2];
      dual_quaternion(skin[j], texels[3 * pass.joint_count + 2 * j], texels[3 * pass.joint_count + 2 * j + 1]);
    }
  }
}

void recordSkinning(const SkinningPass& pass, VkCommandBuffer cmd, SkinningMethod mode) {
  // The previous frame's draw may still read the output: order our writes after it.
  VkBufferMemoryBarrier before = bufferBarrier(pass.output.buffer, VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT,
                                               VK_ACCESS_SHADER_WRITE_BIT);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                       VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 0, nullptr, 1, &before, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pass.pipelines[mode == SkinningMethod::dqs ? 1 : 0]);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pass.pipeline_layout, 0, 1, &pass.set, 0, nullptr);
  const gpu::SkinPush push{pass.vertex_count, pass.joint_count, static_cast<uint32_t>(mode), 0};
  vkCmdPushConstants(cmd, pass.pipeline_layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  if (pass.vertex_count > 0) vkCmdDispatch(cmd, (pass.vertex_count + gpu::kSkinGroupSize - 1) / gpu::kSkinGroupSize, 1, 1);
  VkBufferMemoryBarrier after = bufferBarrier(pass.output.buffer, VK_ACCESS_SHADER_WRITE_BIT,
                                              VK_ACCESS_VERTEX_ATTRIBUTE_READ_BIT | VK_ACCESS_TRANSFER_READ_BIT);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                       VK_PIPELINE_STAGE_VERTEX_INPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 1, &after,
                       0, nullptr);
}

}  // namespace meihua::render
