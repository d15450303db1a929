// meihua render: the offscreen scene renderer. Draws a SceneFrame (performer skinned on
// the GPU, lion head, poles, floor, jump arcs, highlight) with a sun and a shadow map
// into its own sRGB colour + depth target. Knows nothing of windows or UI.
//
// For a window (the editor): call recordSceneFrame into your command buffer, then copy or
// blit `renderer.color.image` (options.color_format, single-sample) into your swapchain
// image: recordSceneFrame leaves it in VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL and visible
// to transfer reads (stage TRANSFER, access TRANSFER_READ), so a vkCmdCopyImage or
// vkCmdBlitImage right after needs no barrier on it.
// Headless: see offscreen.h.
//
// Frames in flight: the renderer has one set of per-frame buffers. updateSceneFrame
// writes them from the host, so the previous submission that used the renderer must
// have completed (wait on its fence) before calling it.
#pragma once

#include "core/mesh/mesh.h"
#include "render/gpu_skinning.h"
#include "render/resources.h"
#include "render/scene.h"

#include <vector>

namespace meihua::render {

struct RendererOptions {
  uint32_t width = 1280, height = 720;   // colour target size, pixels, >= 1
  uint32_t msaa = 0;             // samples (1, 2, 4, 8); 0 = auto: 1 on CPU devices, 4 on GPUs
  uint32_t shadow_map_size = 0;  // texels per side; 0 = auto: 1024 on CPU devices, 2048 on GPUs
  int soft_shadows = -1;         // filtered shadow edges (5-tap PCF): -1 auto (on GPUs), 0 off, 1 on
  // The result's format: R8G8B8A8_SRGB (headless, PNG order) or B8G8R8A8_SRGB (a window
  // whose swapchain is B8G8R8A8: the editor copies the result in without a blit).
  VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;
  SkinningMethod skinning = SkinningMethod::lbs;
  Proportions proportions;       // the performer's skeleton
  // Levels of detail. segments 0 = auto: the performer gets 16 segments and 24 rings a
  // metre on CPU devices (~5.8 k triangles: it is ~150 px tall in a framed 720p view), 48
  // and the default rings on GPUs; the lion head 16 segments on CPU devices (~3.6 k
  // triangles), 40 on GPUs.
  MeshDetail performer_detail{0, 0};
  MeshDetail lion_detail{0, 0};
};

// A mesh drawn with the scene pipelines: DrawVertex positions + sRGB colours + indices.
struct DrawMesh {
  Buffer vertices;  // gpu::DrawVertex[]
  Buffer colors;    // u8vec4[]
  Buffer indices;   // uint32[]
  uint32_t index_count = 0;
};

struct SceneRenderer {
  RendererOptions options;
  DeviceCommands commands;
  Skeleton skeleton{Proportions{}};
  uint32_t width = 0, height = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  uint32_t shadow_size = 0;
  bool soft_shadows = false;  // 5-tap PCF (GPUs) instead of one 2x2 tap (CPU devices)
  size_t performer_vertices = 0, performer_triangles = 0, lion_triangles = 0;

  Image color;          // options.color_format, single-sample: the result
  Image color_msaa;     // when samples > 1
  Image depth;          // D32, `samples` samples
  Image shadow;         // D16/D32 sun depth: a copy of shadow_static, then the performer
  Image shadow_static;  // the poles' sun depth, redrawn only when the poles or the sun's
                        // frustum change (they cast most of the shadow map's texels)
  bool shadow_static_pending = true;  // recordSceneFrame redraws shadow_static
  glm::vec3 light_lo{0.0f}, light_hi{0.0f};  // what the sun's frustum covers (world box)
  VkSampler shadow_sampler = VK_NULL_HANDLE;
  Buffer uniforms;      // gpu::SceneUniforms, host visible
  Buffer readback;      // width*height*4 bytes, host visible

  SkinningPass skin;    // packed path; skin.output is the performer's vertex buffer
  Buffer performer_colors, performer_indices;
  uint32_t performer_index_count = 0;
  DrawMesh lion;        // in the lion-head frame
  DrawMesh stage;       // every pole, in world space
  std::vector<ScenePole> stage_poles;  // what `stage` was built from
  DrawMesh overlay;     // arcs ribbons + highlight marker, rebuilt per frame (host visible)
  size_t overlay_capacity = 0;         // vertices
  uint32_t overlay_arc_indices = 0;

  VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
  VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
  VkDescriptorPool descriptor_pool = VK_NULL_HANDLE;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkPipeline sky_pipeline = VK_NULL_HANDLE;
  VkPipeline floor_pipeline = VK_NULL_HANDLE;             // where shadows can fall
  VkPipeline floor_unshadowed_pipeline = VK_NULL_HANDLE;  // the rest: no shadow lookups
  VkPipeline mesh_pipeline = VK_NULL_HANDLE;         // back faces culled
  VkPipeline overlay_pipeline = VK_NULL_HANDLE;      // two-sided, unlit
  VkPipeline shadow_pipeline = VK_NULL_HANDLE;
  VkCommandPool upload_pool = VK_NULL_HANDLE;

  // Filled by updateSceneFrame:
  glm::mat4 lion_model{1.0f};
  bool show_lion = true;
  glm::vec3 mat_centre{0.0f};
  glm::vec2 mat_half{3.0f};
  glm::vec4 floor_shadow_rect{0.0f};  // min x, min z, max x, max z: where floor shadows can fall
  SkinningMethod skinning = SkinningMethod::lbs;
};

Status createSceneRenderer(SceneRenderer& result, const Device& device, const RendererOptions& options = {});
void destroySceneRenderer(SceneRenderer& renderer, const Device& device);

// New target size (the editor's viewport). The GPU must be idle with the renderer.
void resizeSceneRenderer(SceneRenderer& renderer, const Device& device, uint32_t width, uint32_t height);

// Writes the frame's palette, uniforms and overlay geometry (host writes: see above).
void updateSceneFrame(SceneRenderer& renderer, const Device& device, const SceneFrame& frame);

// Skinning dispatch, shadow pass, main pass (+ MSAA resolve). Result: renderer.color in
// VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, visible to transfer reads. Submit what it records
// (it may redraw the cached pole shadows and marks them done).
void recordSceneFrame(SceneRenderer& renderer, VkCommandBuffer cmd);

// After recordSceneFrame: copies the colour target into renderer.readback (RGBA8 sRGB,
// rows top-down, tightly packed) and makes it visible to the host.
void recordReadback(const SceneRenderer& renderer, VkCommandBuffer cmd);

}  // namespace meihua::render
