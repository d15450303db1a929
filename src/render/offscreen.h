// meihua render: headless rendering. One command buffer and fence that render a
// SceneFrame with a SceneRenderer and read the pixels back to host memory.
#pragma once

#include "render/scene_renderer.h"

#include <cstdint>
#include <vector>

namespace meihua::render {

struct Offscreen {
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkQueryPool timestamps = VK_NULL_HANDLE;  // 2 queries: start and end of the last frame
  double last_gpu_ms = 0.0;                 // GPU time of the last frame (0 if unknown)
};

void createOffscreen(Offscreen& result, const Device& device);
void destroyOffscreen(Offscreen& offscreen, const Device& device);

// Updates, records, submits and waits for one frame; then, unless `rgba` is null, reads
// the pixels back (RGBA8 sRGB, rows top-down, width*height*4 bytes) into it, resized.
void renderFrame(Offscreen& offscreen, const Device& device, SceneRenderer& renderer, const SceneFrame& frame,
                 std::vector<uint8_t>* rgba);

}  // namespace meihua::render
