#include "render/offscreen.h"

#include <cstring>
#include <utility>

namespace meihua::render {

void createOffscreen(Offscreen& result, const Device& device) {
  result = {};
  result.pool = createCommandPool(device, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
  result.cmd = allocateCommandBuffer(device, result.pool);
  result.fence = createFence(device);
  result.timestamps = createTimestampPool(device, 2);
}

void destroyOffscreen(Offscreen& o, const Device& device) {
  destroyHandles(device, o.timestamps, o.fence, o.pool);
  o = {};
}

void renderFrame(Offscreen& o, const Device& device, SceneRenderer& renderer, const SceneFrame& frame,
                 std::vector<uint8_t>* rgba) {
  updateSceneFrame(renderer, device, frame);
  VK_CHECK(vkResetCommandBuffer(o.cmd, 0));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(o.cmd, &begin));
  if (o.timestamps) {
    vkCmdResetQueryPool(o.cmd, o.timestamps, 0, 2);
    vkCmdWriteTimestamp(o.cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, o.timestamps, 0);
  }
  recordSceneFrame(renderer, o.cmd);
  if (rgba) recordReadback(renderer, o.cmd);
  if (o.timestamps) vkCmdWriteTimestamp(o.cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, o.timestamps, 1);
  VK_CHECK(vkEndCommandBuffer(o.cmd));
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &o.cmd;
  VK_CHECK(vkQueueSubmit(device.queue, 1, &submit, o.fence));
  VK_CHECK(vkWaitForFences(device.device, 1, &o.fence, VK_TRUE, UINT64_MAX));
  VK_CHECK(vkResetFences(device.device, 1, &o.fence));
  if (o.timestamps) {
    uint64_t t[2] = {0, 0};
    // VK_NOT_READY cannot happen: the fence has signalled and we wait for results.
    VK_CHECK(vkGetQueryPoolResults(device.device, o.timestamps, 0, 2, sizeof(t), t, sizeof(uint64_t),
                                   VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
    o.last_gpu_ms = static_cast<double>(t[1] - t[0]) * device.properties.limits.timestampPeriod * 1e-6;
  }
  if (rgba) {
    const size_t bytes = size_t(renderer.width) * renderer.height * 4;
    rgba->resize(bytes);
    std::memcpy(rgba->data(), renderer.readback.data, bytes);
    if (renderer.options.color_format == VK_FORMAT_B8G8R8A8_SRGB) {
      for (size_t i = 0; i < bytes; i += 4) std::swap((*rgba)[i], (*rgba)[i + 2]);
    }
  }
}

}  // namespace meihua::render
