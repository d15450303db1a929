#include "render/scene_renderer.h"

#include "render/gpu_layout.h"
#include "render/scene_bounds.h"
#include "shaders/floor.frag.h"
#include "shaders/floor.vert.h"
#include "shaders/mesh.frag.h"
#include "shaders/mesh.vert.h"
#include "shaders/shadow.vert.h"
#include "shaders/sky.frag.h"
#include "shaders/sky.vert.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meihua::render {
namespace {

constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

// Where the sun is (toward it), the light colours and the sky: a warm late afternoon.
const glm::vec3 kSunDirection = glm::normalize(glm::vec3(-0.45f, 0.80f, 0.50f));
constexpr float kFloorHalfSize = 60.0f;  // metres: the floor square fades into the horizon
constexpr float kFloorCellSize = 3.75f;  // metres: the floor grid the haze is interpolated over
constexpr float kFloorShadowMargin = 0.5f;   // metres around where floor shadows can fall
constexpr float kFloorSeamOverlap = 0.25f;   // metres the unshadowed floor overlaps it (< margin)

enum class VertexInput { none, mesh, position_only };

struct PipelineDesc {
  std::span<const uint32_t> vert;
  std::span<const uint32_t> frag;  // empty: depth only
  VertexInput input = VertexInput::mesh;
  VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
  bool depth_test = true, depth_write = true;
  bool depth_bias = false;
  bool color = true;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;
  VkFormat depth_format = kDepthFormat;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkBool32 soft_shadows = VK_FALSE;  // specialisation constant 0 of the fragment shaders
  VkBool32 floor_shadows = VK_TRUE;  // specialisation constant 1 (floor.frag)
};

VkPipeline createPipeline(const Device& device, VkPipelineLayout layout, const PipelineDesc& d) {
  VkShaderModule vert = createShaderModule(device, d.vert);
  VkShaderModule frag = d.frag.empty() ? VK_NULL_HANDLE : createShaderModule(device, d.frag);
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vert;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = frag;
  stages[1].pName = "main";
  const VkSpecializationMapEntry entries[2] = {{gpu::kSoftShadowsConstant, offsetof(PipelineDesc, soft_shadows), sizeof(VkBool32)},
                                                {gpu::kFloorShadowsConstant, offsetof(PipelineDesc, floor_shadows), sizeof(VkBool32)}};
  VkSpecializationInfo specialization{2, entries, sizeof(PipelineDesc), &d};
  stages[1].pSpecializationInfo = &specialization;

  VkVertexInputBindingDescription bindings[2] = {{gpu::kDrawVertexStream, sizeof(gpu::DrawVertex), VK_VERTEX_INPUT_RATE_VERTEX},
                                                 {gpu::kColorStream, sizeof(glm::u8vec4), VK_VERTEX_INPUT_RATE_VERTEX}};
  VkVertexInputAttributeDescription attributes[3] = {
      {gpu::kPositionLocation, gpu::kDrawVertexStream, VK_FORMAT_R32G32B32_SFLOAT, offsetof(gpu::DrawVertex, position)},
      {gpu::kNormalLocation, gpu::kDrawVertexStream, VK_FORMAT_R32_UINT, offsetof(gpu::DrawVertex, normal)},
      {gpu::kColorLocation, gpu::kColorStream, VK_FORMAT_R8G8B8A8_UNORM, 0}};
  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  if (d.input == VertexInput::mesh) {
    vertex_input.vertexBindingDescriptionCount = 2;
    vertex_input.pVertexBindingDescriptions = bindings;
    vertex_input.vertexAttributeDescriptionCount = 3;
    vertex_input.pVertexAttributeDescriptions = attributes;
  } else if (d.input == VertexInput::position_only) {
    vertex_input.vertexBindingDescriptionCount = 1;
    vertex_input.pVertexBindingDescriptions = bindings;
    vertex_input.vertexAttributeDescriptionCount = 1;
    vertex_input.pVertexAttributeDescriptions = attributes;
  }
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = d.cull;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  raster.depthBiasEnable = d.depth_bias;
  raster.depthBiasConstantFactor = 2.0f;
  raster.depthBiasSlopeFactor = 2.5f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = d.samples;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = d.depth_test;
  depth.depthWriteEnable = d.depth_write;
  depth.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  VkPipelineColorBlendAttachmentState blend_attachment{};
  blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT |
                                    VK_COLOR_COMPONENT_A_BIT;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = d.color ? 1 : 0;
  blend.pAttachments = &blend_attachment;
  VkDynamicState dynamic_states[2] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  const VkFormat color_format = d.color_format;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = d.color ? 1 : 0;
  rendering.pColorAttachmentFormats = &color_format;
  rendering.depthAttachmentFormat = d.depth_format;

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.pNext = &rendering;
  info.stageCount = frag ? 2 : 1;
  info.pStages = stages;
  info.pVertexInputState = &vertex_input;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewport;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blend;
  info.pDynamicState = &dynamic;
  info.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  VK_CHECK(vkCreateGraphicsPipelines(device.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline));
  destroyHandles(device, vert, frag);
  return pipeline;
}

// CPU-side geometry in the draw format, appended to by the builders below.
struct Geometry {
  std::vector<gpu::DrawVertex> vertices;
  std::vector<glm::u8vec4> colors;
  std::vector<uint32_t> indices;

  void append(const Mesh& mesh, const glm::mat4& m) {
    const uint32_t base = static_cast<uint32_t>(vertices.size());
    const glm::mat3 nm = glm::transpose(glm::inverse(glm::mat3(m)));
    for (size_t i = 0; i < mesh.positions.size(); ++i) {
      vertices.push_back({glm::vec3(m * glm::vec4(mesh.positions[i], 1.0f)),
                          gpu::pack_snorm10(glm::normalize(nm * mesh.normals[i]))});
      colors.push_back(mesh.colors[i]);
    }
    for (uint32_t idx : mesh.indices) indices.push_back(base + idx);
  }
  void quad(const glm::vec3& a, const glm::vec3& b, const glm::vec3& c, const glm::vec3& d, glm::u8vec4 color) {
    const uint32_t base = static_cast<uint32_t>(vertices.size());
    const uint32_t up = gpu::pack_snorm10({0.0f, 1.0f, 0.0f});
    for (const glm::vec3& p : {a, b, c, d}) {
      vertices.push_back({p, up});
      colors.push_back(color);
    }
    for (uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) indices.push_back(base + k);
  }
};

void destroyDrawMesh(DrawMesh& mesh, const Device& device) {
  destroyHandles(device, mesh.indices, mesh.colors, mesh.vertices);
  mesh = {};
}

// `host`: keep it host visible (rewritten often) rather than device local.
void createDrawMesh(DrawMesh& result, const Device& device, VkCommandPool pool, const Geometry& g, bool host) {
  result = {};
  const VkMemoryPropertyFlags mem = host ? VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT : VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT;
  const VkBufferUsageFlags dst = VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  createBuffer(result.vertices, device, std::max<size_t>(1, g.vertices.size()) * sizeof(gpu::DrawVertex),
               VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | dst, mem);
  createBuffer(result.colors, device, std::max<size_t>(1, g.colors.size()) * sizeof(glm::u8vec4),
               VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | dst, mem);
  createBuffer(result.indices, device, std::max<size_t>(1, g.indices.size()) * sizeof(uint32_t),
               VK_BUFFER_USAGE_INDEX_BUFFER_BIT | dst, mem);
  uploadBuffer(device, pool, result.vertices, g.vertices.data(), g.vertices.size() * sizeof(gpu::DrawVertex));
  uploadBuffer(device, pool, result.colors, g.colors.data(), g.colors.size() * sizeof(glm::u8vec4));
  uploadBuffer(device, pool, result.indices, g.indices.data(), g.indices.size() * sizeof(uint32_t));
  result.index_count = static_cast<uint32_t>(g.indices.size());
}

bool same_poles(const std::vector<ScenePole>& a, const std::vector<ScenePole>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].id != b[i].id || a[i].x != b[i].x || a[i].z != b[i].z || a[i].height != b[i].height ||
        a[i].radius != b[i].radius) {
      return false;
    }
  }
  return true;
}

void createTargets(SceneRenderer& r, const Device& device, uint32_t width, uint32_t height) {
  r.width = std::max(1u, width);
  r.height = std::max(1u, height);
  createImage(r.color, device, r.width, r.height, r.options.color_format,
              VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);
  if (r.samples != VK_SAMPLE_COUNT_1_BIT) {
    createImage(r.color_msaa, device, r.width, r.height, r.options.color_format, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT, r.samples);
  }
  createImage(r.depth, device, r.width, r.height, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, r.samples);
  createBuffer(r.readback, device, VkDeviceSize(r.width) * r.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
}

void destroyTargets(SceneRenderer& r, const Device& device) {
  destroyHandles(device, r.readback, r.depth, r.color_msaa, r.color);
}

// A low-poly sphere of radius 1 (the highlight marker).
Mesh marker_sphere() {
  Mesh m;
  const int rings = 8, segs = 12;
  for (int i = 0; i <= rings; ++i) {
    const float v = kPi * static_cast<float>(i) / rings;
    for (int j = 0; j <= segs; ++j) {
      const float u = 2.0f * kPi * static_cast<float>(j) / segs;
      const glm::vec3 p(std::sin(v) * std::cos(u), std::cos(v), std::sin(v) * std::sin(u));
      m.positions.push_back(p);
      m.normals.push_back(p);
      m.colors.push_back({60, 230, 255, 255});
    }
  }
  for (int i = 0; i < rings; ++i) {
    for (int j = 0; j < segs; ++j) {
      const uint32_t a = static_cast<uint32_t>(i * (segs + 1) + j), b = a + segs + 1;
      for (uint32_t k : {a, a + 1, b, a + 1, b + 1, b}) m.indices.push_back(k);
    }
  }
  return m;
}

void setViewport(VkCommandBuffer cmd, uint32_t w, uint32_t h) {
  VkViewport vp{0.0f, 0.0f, static_cast<float>(w), static_cast<float>(h), 0.0f, 1.0f};
  VkRect2D sc{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &vp);
  vkCmdSetScissor(cmd, 0, 1, &sc);
}

void pushDraw(const SceneRenderer& r, VkCommandBuffer cmd, const glm::mat4& model, const glm::vec4& tint) {
  const gpu::DrawPush push{model, tint};
  vkCmdPushConstants(cmd, r.pipeline_layout, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(push),
                     &push);
}

void bindMesh(VkCommandBuffer cmd, VkBuffer vertices, VkBuffer colors, VkBuffer indices) {
  const VkBuffer buffers[2] = {vertices, colors};
  const VkDeviceSize offsets[2] = {0, 0};
  vkCmdBindVertexBuffers(cmd, gpu::kDrawVertexStream, 2, buffers, offsets);  // and kColorStream
  vkCmdBindIndexBuffer(cmd, indices, 0, VK_INDEX_TYPE_UINT32);
}

// One rectangle of the floor (min x, min z, max x, max z), as a grid of cells of about
// kFloorCellSize (floor.vert reads the push constants this way).
void drawFloorRect(const SceneRenderer& r, VkCommandBuffer cmd, const glm::vec4& rect) {
  const glm::vec2 size(rect.z - rect.x, rect.w - rect.y);
  if (!(size.x > 0.0f) || !(size.y > 0.0f)) return;
  const glm::vec2 cells = glm::clamp(glm::ceil(size / kFloorCellSize), glm::vec2(1.0f), glm::vec2(64.0f));
  glm::mat4 m(0.0f);
  m[0] = rect;
  m[1] = glm::vec4(cells, 0.0f, 0.0f);
  m[3] = glm::vec4(r.mat_centre, 1.0f);
  pushDraw(r, cmd, m, glm::vec4(r.mat_half, 0.0f, 0.0f));
  vkCmdDraw(cmd, 6u * static_cast<uint32_t>(cells.x) * static_cast<uint32_t>(cells.y), 1, 0, 0);
}

// The draws that cast shadows and are lit: the poles (drawStage), the performer and the
// lion head (drawPerformer).
void drawStage(const SceneRenderer& r, VkCommandBuffer cmd) {
  if (r.stage.index_count == 0) return;
  bindMesh(cmd, r.stage.vertices.buffer, r.stage.colors.buffer, r.stage.indices.buffer);
  pushDraw(r, cmd, glm::mat4(1.0f), glm::vec4(1.0f, 1.0f, 1.0f, 0.0f));
  vkCmdDrawIndexed(cmd, r.stage.index_count, 1, 0, 0, 0);
}

void drawPerformer(const SceneRenderer& r, VkCommandBuffer cmd) {
  const glm::vec4 lit(1.0f, 1.0f, 1.0f, 0.0f);
  bindMesh(cmd, r.skin.output.buffer, r.performer_colors.buffer, r.performer_indices.buffer);
  pushDraw(r, cmd, glm::mat4(1.0f), lit);
  vkCmdDrawIndexed(cmd, r.performer_index_count, 1, 0, 0, 0);
  if (r.show_lion) {
    bindMesh(cmd, r.lion.vertices.buffer, r.lion.colors.buffer, r.lion.indices.buffer);
    pushDraw(r, cmd, r.lion_model, lit);
    vkCmdDrawIndexed(cmd, r.lion.index_count, 1, 0, 0, 0);
  }
}

}  // namespace

Status createSceneRenderer(SceneRenderer& r, const Device& device, const RendererOptions& options) {
  r = {};
  if (options.width == 0 || options.height == 0 || options.width > 16384 || options.height > 16384) {
    return Status::error(Status::failed, "renderer size " + std::to_string(options.width) + "x" +
                                             std::to_string(options.height) + " is out of range (1..16384)");
  }
  if (options.color_format != VK_FORMAT_R8G8B8A8_SRGB && options.color_format != VK_FORMAT_B8G8R8A8_SRGB) {
    return Status::error(Status::failed, "renderer colour format " + std::to_string(options.color_format) +
                                             " is not R8G8B8A8_SRGB or B8G8R8A8_SRGB");
  }
  r.options = options;
  r.commands = device.commands;
  r.skeleton = Skeleton(options.proportions);
  r.skinning = options.skinning;
  r.upload_pool = createCommandPool(device, VK_COMMAND_POOL_CREATE_TRANSIENT_BIT);

  uint32_t samples = options.msaa ? options.msaa : (device.is_cpu ? 1u : 4u);
  while (samples > 1 && !(device.color_depth_samples & samples)) samples >>= 1;
  r.samples = static_cast<VkSampleCountFlagBits>(samples);
  r.shadow_size = options.shadow_map_size ? options.shadow_map_size : (device.is_cpu ? 1024u : 2048u);
  r.soft_shadows = options.soft_shadows < 0 ? !device.is_cpu : options.soft_shadows != 0;

  // Shadow map: D16 is enough for a stage a few metres deep; filter it if we can.
  VkFormat shadow_format = VK_FORMAT_D16_UNORM;
  VkFormatProperties fp;
  vkGetPhysicalDeviceFormatProperties(device.physical, shadow_format, &fp);
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_FORMAT_FEATURE_SAMPLED_IMAGE_BIT;
  if ((fp.optimalTilingFeatures & need) != need) {
    shadow_format = kDepthFormat;
    vkGetPhysicalDeviceFormatProperties(device.physical, shadow_format, &fp);
  }
  const bool linear = fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT;
  createImage(r.shadow, device, r.shadow_size, r.shadow_size, shadow_format,
              VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT);
  createImage(r.shadow_static, device, r.shadow_size, r.shadow_size, shadow_format,
              VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT);
  VkSamplerCreateInfo sampler{VK_STRUCTURE_TYPE_SAMPLER_CREATE_INFO};
  sampler.magFilter = sampler.minFilter = linear ? VK_FILTER_LINEAR : VK_FILTER_NEAREST;
  sampler.mipmapMode = VK_SAMPLER_MIPMAP_MODE_NEAREST;
  sampler.addressModeU = sampler.addressModeV = sampler.addressModeW = VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER;
  sampler.borderColor = VK_BORDER_COLOR_FLOAT_OPAQUE_WHITE;
  sampler.compareEnable = VK_TRUE;
  sampler.compareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  sampler.maxLod = 0.0f;
  VK_CHECK(vkCreateSampler(device.device, &sampler, nullptr, &r.shadow_sampler));

  createTargets(r, device, options.width, options.height);
  createBuffer(r.uniforms, device, sizeof(gpu::SceneUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
               VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);

  // Meshes: the level of detail follows the device (lavapipe's raster budget, docs/lavapipe.md).
  MeshDetail performer_detail = options.performer_detail;
  if (performer_detail.segments == 0) {
    performer_detail.segments = device.is_cpu ? 16 : 48;
    if (performer_detail.rings_per_metre == 0 && device.is_cpu) performer_detail.rings_per_metre = 24;
  }
  MeshDetail lion_detail = options.lion_detail;
  if (lion_detail.segments == 0) lion_detail.segments = device.is_cpu ? 16 : 40;
  const SkinnedMesh performer = build_performer_mesh(r.skeleton, performer_detail);
  r.performer_vertices = performer.vertex_count();
  r.performer_triangles = performer.triangle_count();
  createSkinningPass(r.skin, device, r.upload_pool, GpuSkinLayout::packed, performer);
  createBuffer(r.performer_colors, device, std::max<size_t>(1, performer.colors.size()) * 4,
               VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  uploadBuffer(device, r.upload_pool, r.performer_colors, performer.colors.data(), performer.colors.size() * 4);
  createBuffer(r.performer_indices, device, std::max<size_t>(1, performer.indices.size()) * 4,
               VK_BUFFER_USAGE_INDEX_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  uploadBuffer(device, r.upload_pool, r.performer_indices, performer.indices.data(), performer.indices.size() * 4);
  r.performer_index_count = static_cast<uint32_t>(performer.indices.size());

  Geometry lion;
  const Mesh lion_mesh = build_lion_head_mesh(lion_detail);
  lion.append(lion_mesh, glm::mat4(1.0f));
  r.lion_triangles = lion_mesh.triangle_count();
  createDrawMesh(r.lion, device, r.upload_pool, lion, false);

  // Descriptors: the scene uniforms and the shadow map, shared by every draw.
  VkDescriptorSetLayoutBinding bindings[2] = {
      {gpu::kSceneUniformsBinding, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1, VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr},
      {gpu::kShadowMapBinding, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1, VK_SHADER_STAGE_FRAGMENT_BIT, nullptr}};
  createLayouts(device, bindings, {VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, 0, sizeof(gpu::DrawPush)},
                r.set_layout, r.pipeline_layout);
  const VkDescriptorPoolSize sizes[2] = {{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1}, {VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 1}};
  createSingleDescriptorSet(device, r.set_layout, sizes, r.descriptor_pool, r.set);
  VkDescriptorBufferInfo ubo{r.uniforms.buffer, 0, sizeof(gpu::SceneUniforms)};
  VkDescriptorImageInfo shadow_info{r.shadow_sampler, r.shadow.view, VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL};
  VkWriteDescriptorSet writes[2] = {{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}, {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET}};
  writes[0].dstSet = r.set;
  writes[0].dstBinding = gpu::kSceneUniformsBinding;
  writes[0].descriptorCount = 1;
  writes[0].descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
  writes[0].pBufferInfo = &ubo;
  writes[1].dstSet = r.set;
  writes[1].dstBinding = gpu::kShadowMapBinding;
  writes[1].descriptorCount = 1;
  writes[1].descriptorType = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
  writes[1].pImageInfo = &shadow_info;
  vkUpdateDescriptorSets(device.device, 2, writes, 0, nullptr);

  // The main pass's pipelines share its targets and the shading options.
  auto main_pass = [&](std::span<const uint32_t> vert, std::span<const uint32_t> frag, VertexInput input, VkCullModeFlags cull) {
    PipelineDesc d{vert, frag, input, cull};
    d.samples = r.samples;
    d.color_format = options.color_format;
    d.soft_shadows = r.soft_shadows;
    return d;
  };
  PipelineDesc sky = main_pass(spv_sky_vert, spv_sky_frag, VertexInput::none, VK_CULL_MODE_NONE);
  sky.depth_write = false;
  r.sky_pipeline = createPipeline(device, r.pipeline_layout, sky);
  PipelineDesc floor = main_pass(spv_floor_vert, spv_floor_frag, VertexInput::none, VK_CULL_MODE_NONE);
  r.floor_pipeline = createPipeline(device, r.pipeline_layout, floor);
  floor.floor_shadows = VK_FALSE;
  r.floor_unshadowed_pipeline = createPipeline(device, r.pipeline_layout, floor);
  PipelineDesc mesh = main_pass(spv_mesh_vert, spv_mesh_frag, VertexInput::mesh, VK_CULL_MODE_BACK_BIT);
  r.mesh_pipeline = createPipeline(device, r.pipeline_layout, mesh);
  PipelineDesc overlay = mesh;
  overlay.cull = VK_CULL_MODE_NONE;
  r.overlay_pipeline = createPipeline(device, r.pipeline_layout, overlay);
  PipelineDesc shadow{spv_shadow_vert, {}, VertexInput::position_only, VK_CULL_MODE_NONE};
  shadow.color = false;
  shadow.depth_bias = true;
  shadow.depth_format = shadow_format;
  r.shadow_pipeline = createPipeline(device, r.pipeline_layout, shadow);
  return Status::success();
}

void destroySceneRenderer(SceneRenderer& r, const Device& device) {
  if (!device.device) return;
  vkDeviceWaitIdle(device.device);
  destroyHandles(device, r.shadow_pipeline, r.overlay_pipeline, r.mesh_pipeline, r.floor_pipeline,
                 r.floor_unshadowed_pipeline, r.sky_pipeline, r.descriptor_pool, r.pipeline_layout, r.set_layout);
  destroyDrawMesh(r.overlay, device);
  destroyDrawMesh(r.stage, device);
  destroyDrawMesh(r.lion, device);
  destroyHandles(device, r.performer_indices, r.performer_colors);
  destroySkinningPass(r.skin, device);
  destroyHandle(device, r.uniforms);
  destroyTargets(r, device);
  destroyHandles(device, r.shadow_sampler, r.shadow_static, r.shadow, r.upload_pool);
  r = {};
}

void resizeSceneRenderer(SceneRenderer& r, const Device& device, uint32_t width, uint32_t height) {
  if (width == r.width && height == r.height) return;
  destroyTargets(r, device);
  createTargets(r, device, width, height);
}

void updateSceneFrame(SceneRenderer& r, const Device& device, const SceneFrame& frame) {
  // Palette: world joint matrices times inverse bind (bind pose when none are given).
  std::vector<glm::mat4> skin(kJointCount, glm::mat4(1.0f));
  if (frame.joint_model.size() >= static_cast<size_t>(kJointCount)) {
    SkinningPaletteJob{std::span<const glm::mat4>(frame.joint_model).first(kJointCount), r.skeleton.inverse_bind_model(),
                       skin}
        .run();
  }
  setSkinningPalette(r.skin, skin);
  r.lion_model = frame.lion_head;
  r.show_lion = frame.show_lion_head;

  // The stage: rebuilt only when the poles change.
  const bool stage_changed = !same_poles(frame.poles, r.stage_poles) || r.stage.vertices.buffer == VK_NULL_HANDLE;
  if (stage_changed) {
    vkDeviceWaitIdle(device.device);
    destroyDrawMesh(r.stage, device);
    Geometry g;
    for (const ScenePole& p : frame.poles) {
      if (!(p.radius > 0.0f) || !(p.height > 0.0f)) continue;
      g.append(build_pole_mesh(p.radius, p.height, 28), glm::translate(glm::mat4(1.0f), glm::vec3(p.x, 0.0f, p.z)));
    }
    createDrawMesh(r.stage, device, r.upload_pool, g, false);
    r.stage_poles = frame.poles;
  }

  // Bounds of the stage (the poles and the performer): the mat, the sun's frustum
  // (render/scene_bounds.h).
  const PoleBounds poles = pole_bounds(frame.poles);
  glm::vec3 pole_lo = poles.axis_lo, pole_hi = poles.axis_hi;
  const glm::vec3 root = frame.joint_model.empty() ? glm::vec3(0.0f) : glm::vec3(frame.joint_model[0][3]);
  glm::vec3 performer_lo, performer_hi;
  performer_bounds(root, performer_lo, performer_hi);
  if (frame.poles.empty()) {
    pole_lo = performer_lo;
    pole_hi = performer_hi;
  }
  // The sun's frustum covers the poles with room for the performer above and around them,
  // and follows the performer only when it leaves that box: then the cached pole shadows
  // are redrawn (rarely; never in the demo).
  const bool inside = glm::all(glm::greaterThanEqual(performer_lo, r.light_lo)) && glm::all(glm::lessThanEqual(performer_hi, r.light_hi));
  if (stage_changed || !inside) {
    light_bounds(performer_lo, performer_hi, poles, !frame.poles.empty(), r.light_lo, r.light_hi);
    r.shadow_static_pending = true;
  }
  const glm::vec3 lo = r.light_lo, hi = r.light_hi;
  r.mat_centre = glm::vec3((pole_lo.x + pole_hi.x) * 0.5f, 0.0f, (pole_lo.z + pole_hi.z) * 0.5f);
  r.mat_half = glm::vec2(pole_hi.x - pole_lo.x, pole_hi.z - pole_lo.z) * 0.5f + glm::vec2(0.9f);

  // Where on the floor a shadow can fall: the caster bounds and their projection along
  // the sun onto y = 0, with a margin. The floor outside it is drawn without shadow lookups.
  r.floor_shadow_rect = floor_shadow_rect(lo, hi, kSunDirection, glm::vec2(r.mat_centre.x, r.mat_centre.z), r.mat_half,
                                          kFloorShadowMargin, kFloorHalfSize);
  const SunFrustum sun = sun_frustum(lo, hi, kSunDirection);

  const float aspect = static_cast<float>(r.width) / static_cast<float>(r.height);
  const glm::mat4 view_proj = frame.camera.projection(aspect) * frame.camera.view();
  gpu::SceneUniforms u{};
  u.view_proj = view_proj;
  u.light_view_proj = sun.projection * sun.view;
  u.inv_view_proj = glm::inverse(view_proj);
  u.camera_position = glm::vec4(frame.camera.position(), 1.0f);
  u.sun_direction = glm::vec4(kSunDirection, 0.0f);
  u.sun_color = glm::vec4(glm::vec3(1.0f, 0.90f, 0.76f) * 2.4f, 0.85f);
  u.sky_zenith = glm::vec4(0.05f, 0.14f, 0.42f, 1.0f);
  u.sky_horizon = glm::vec4(0.70f, 0.58f, 0.46f, 1.0f);
  u.ground_color = glm::vec4(0.15f, 0.13f, 0.12f, kFloorHalfSize);
  u.highlight = frame.highlight ? glm::vec4(*frame.highlight, 0.06f) : glm::vec4(0.0f);
  u.params = glm::vec4(1.0f / static_cast<float>(r.shadow_size), frame.time, 0.55f, r.soft_shadows ? 1.0f : 0.0f);
  std::memcpy(r.uniforms.data, &u, sizeof(u));

  // Overlay: each jump arc as a ribbon facing the camera, plus the highlight marker.
  Geometry g;
  const glm::vec3 eye = frame.camera.position();
  for (const SceneArc& arc : frame.arcs) {
    for (size_t i = 0; i + 1 < arc.points.size(); ++i) {
      const glm::vec3 a = arc.points[i], b = arc.points[i + 1];
      const glm::vec3 d = b - a;
      glm::vec3 side = glm::cross(d, (a + b) * 0.5f - eye);
      const float len = glm::length(side);
      if (!(len > 1e-9f)) continue;
      side *= 0.018f / len;
      g.quad(a - side, b - side, b + side, a + side, arc.color);
    }
  }
  r.overlay_arc_indices = static_cast<uint32_t>(g.indices.size());
  if (frame.highlight) {
    const glm::mat4 m = glm::scale(glm::translate(glm::mat4(1.0f), *frame.highlight), glm::vec3(0.06f));
    g.append(marker_sphere(), m);
  }
  if (g.vertices.size() > r.overlay_capacity || g.indices.size() * 4 > r.overlay.indices.size) {
    vkDeviceWaitIdle(device.device);
    destroyDrawMesh(r.overlay, device);
    Geometry reserve = g;
    const size_t cap = std::max<size_t>(1024, g.vertices.size() * 2);
    reserve.vertices.resize(cap);
    reserve.colors.resize(cap);
    reserve.indices.resize(cap * 2);
    createDrawMesh(r.overlay, device, r.upload_pool, reserve, true);
    r.overlay_capacity = cap;
  } else {
    // An empty overlay has null data(): memcpy from null is undefined even for 0 bytes.
    if (!g.vertices.empty()) {
      std::memcpy(r.overlay.vertices.data, g.vertices.data(), g.vertices.size() * sizeof(gpu::DrawVertex));
    }
    if (!g.colors.empty()) std::memcpy(r.overlay.colors.data, g.colors.data(), g.colors.size() * sizeof(glm::u8vec4));
    if (!g.indices.empty()) std::memcpy(r.overlay.indices.data, g.indices.data(), g.indices.size() * sizeof(uint32_t));
  }
  r.overlay.index_count = static_cast<uint32_t>(g.indices.size());
}

// A depth attachment in DEPTH_ATTACHMENT_OPTIMAL that clears to the far plane (1).
static VkRenderingAttachmentInfo depthAttachment(VkImageView view, VkAttachmentLoadOp load, VkAttachmentStoreOp store) {
  VkRenderingAttachmentInfo a{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  a.imageView = view;
  a.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  a.loadOp = load;
  a.storeOp = store;
  a.clearValue.depthStencil = {1.0f, 0};
  return a;
}

// One layer over the whole of a `width` x `height` target; `color` may be null.
static VkRenderingInfo renderingInfo(uint32_t width, uint32_t height, const VkRenderingAttachmentInfo* color,
                                     const VkRenderingAttachmentInfo* depth) {
  VkRenderingInfo info{VK_STRUCTURE_TYPE_RENDERING_INFO};
  info.renderArea = {{0, 0}, {width, height}};
  info.layerCount = 1;
  info.colorAttachmentCount = color ? 1 : 0;
  info.pColorAttachments = color;
  info.pDepthAttachment = depth;
  return info;
}

void recordSceneFrame(SceneRenderer& r, VkCommandBuffer cmd) {
  const DeviceCommands* vk = &r.commands;
  recordSkinning(r.skin, cmd, r.skinning);

  // Shadow pass: the cached pole depth (redrawn when pending), copied into the shadow map,
  // then the performer and the lion head drawn over it.
  const VkPipelineStageFlags depth_stages = VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  // One depth-only pass from the sun into `target`, cleared first or loaded.
  auto sun_pass = [&](const Image& target, VkAttachmentLoadOp load, void (*draw)(const SceneRenderer&, VkCommandBuffer)) {
    const VkRenderingAttachmentInfo shadow_depth = depthAttachment(target.view, load, VK_ATTACHMENT_STORE_OP_STORE);
    const VkRenderingInfo shadow_info = renderingInfo(r.shadow_size, r.shadow_size, nullptr, &shadow_depth);
    vk->begin_rendering(cmd, &shadow_info);
    setViewport(cmd, r.shadow_size, r.shadow_size);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.shadow_pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.pipeline_layout, 0, 1, &r.set, 0, nullptr);
    draw(r, cmd);
    vk->end_rendering(cmd);
  };
  if (r.shadow_static_pending) {
    VkImageMemoryBarrier to_depth = imageBarrier(r.shadow_static.image, VK_ACCESS_TRANSFER_READ_BIT,
                                                 VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                                 VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, depth_stages, 0, 0, nullptr, 0, nullptr, 1, &to_depth);
    sun_pass(r.shadow_static, VK_ATTACHMENT_LOAD_OP_CLEAR, drawStage);
    VkImageMemoryBarrier to_src = imageBarrier(r.shadow_static.image, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                                               VK_ACCESS_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                               VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
    vkCmdPipelineBarrier(cmd, depth_stages, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1, &to_src);
    r.shadow_static_pending = false;
  }
  VkImageMemoryBarrier to_dst = imageBarrier(r.shadow.image, VK_ACCESS_SHADER_READ_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                                             VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0, nullptr, 1,
                       &to_dst);
  VkImageCopy copy{};
  copy.srcSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  copy.dstSubresource = {VK_IMAGE_ASPECT_DEPTH_BIT, 0, 0, 1};
  copy.extent = {r.shadow_size, r.shadow_size, 1};
  vkCmdCopyImage(cmd, r.shadow_static.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, r.shadow.image,
                 VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  VkImageMemoryBarrier to_depth = imageBarrier(r.shadow.image, VK_ACCESS_TRANSFER_WRITE_BIT,
                                               VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                                               VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL,
                                               VK_IMAGE_ASPECT_DEPTH_BIT);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, depth_stages, 0, 0, nullptr, 0, nullptr, 1, &to_depth);
  sun_pass(r.shadow, VK_ATTACHMENT_LOAD_OP_LOAD, drawPerformer);

  VkImageMemoryBarrier barriers[4];
  uint32_t n = 0;
  barriers[n++] = imageBarrier(r.shadow.image, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, VK_ACCESS_SHADER_READ_BIT,
                               VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_DEPTH_STENCIL_READ_ONLY_OPTIMAL,
                               VK_IMAGE_ASPECT_DEPTH_BIT);
  barriers[n++] = imageBarrier(r.color.image, VK_ACCESS_TRANSFER_READ_BIT, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                               VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  barriers[n++] = imageBarrier(r.depth.image, VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT,
                               VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_READ_BIT,
                               VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, VK_IMAGE_ASPECT_DEPTH_BIT);
  if (r.color_msaa.image) {
    barriers[n++] = imageBarrier(r.color_msaa.image, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                                 VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                                 VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL);
  }
  vkCmdPipelineBarrier(cmd,
                       VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT |
                           VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                       VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT |
                           VK_PIPELINE_STAGE_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT,
                       0, 0, nullptr, 0, nullptr, n, barriers);

  // Main pass.
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the sky covers every pixel
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  if (r.color_msaa.image) {
    color.imageView = r.color_msaa.view;
    color.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
    color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
    color.resolveImageView = r.color.view;
    color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  } else {
    color.imageView = r.color.view;
  }
  const VkRenderingAttachmentInfo depth = depthAttachment(r.depth.view, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_DONT_CARE);
  const VkRenderingInfo info = renderingInfo(r.width, r.height, &color, &depth);
  vk->begin_rendering(cmd, &info);
  setViewport(cmd, r.width, r.height);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.pipeline_layout, 0, 1, &r.set, 0, nullptr);

  // Near to far, so depth testing skips the hidden fragments: the solids, the floor,
  // then the sky only where nothing else was drawn (depth still at the clear value 1).
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.mesh_pipeline);
  drawStage(r, cmd);
  drawPerformer(r, cmd);

  // The floor: where shadows can fall with the shadowed pipeline, the four rectangles
  // around it without. Their grids do not share vertices along the seams, so each outer
  // rectangle reaches kFloorSeamOverlap into its neighbours (no cracks at T-junctions);
  // the overlap lies inside the shadowed rectangle's margin, where no shadow falls, so
  // both pipelines shade it alike.
  const glm::vec4 in = r.floor_shadow_rect;
  const float e = kFloorHalfSize, o = kFloorSeamOverlap;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.floor_pipeline);
  drawFloorRect(r, cmd, in);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.floor_unshadowed_pipeline);
  drawFloorRect(r, cmd, {-e, -e, e, in.y + o});
  drawFloorRect(r, cmd, {-e, in.w - o, e, e});
  drawFloorRect(r, cmd, {-e, in.y - o, in.x + o, in.w + o});
  drawFloorRect(r, cmd, {in.z - o, in.y - o, e, in.w + o});

  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.sky_pipeline);
  pushDraw(r, cmd, glm::mat4(1.0f), glm::vec4(1.0f));
  vkCmdDraw(cmd, 6 * gpu::kSkyCells * gpu::kSkyCells, 1, 0, 0);

  if (r.overlay.index_count > 0) {
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, r.overlay_pipeline);
    bindMesh(cmd, r.overlay.vertices.buffer, r.overlay.colors.buffer, r.overlay.indices.buffer);
    pushDraw(r, cmd, glm::mat4(1.0f), glm::vec4(1.0f, 1.0f, 1.0f, 1.0f));
    vkCmdDrawIndexed(cmd, r.overlay.index_count, 1, 0, 0, 0);
  }
  vk->end_rendering(cmd);

  VkImageMemoryBarrier to_src = imageBarrier(r.color.image, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT,
                                             VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr,
                       0, nullptr, 1, &to_src);
}

void recordReadback(const SceneRenderer& r, VkCommandBuffer cmd) {
  VkBufferImageCopy region{};
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {r.width, r.height, 1};
  vkCmdCopyImageToBuffer(cmd, r.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, r.readback.buffer, 1, &region);
  VkBufferMemoryBarrier to_host = bufferBarrier(r.readback.buffer, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT);
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &to_host, 0,
                       nullptr);
}

}  // namespace meihua::render
