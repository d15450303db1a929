#include "perf/gpu_timer.h"

#include "perf/timing.h"
#include "render/resources.h"
#include "render/vk_check.h"

namespace meihua::bench {

void createGpuTimer(GpuTimer& result, const render::Device& device) {
  result = {};
  VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  q.queryType = VK_QUERY_TYPE_TIMESTAMP;
  q.queryCount = 2;
  VK_CHECK(vkCreateQueryPool(device.device, &q, nullptr, &result.queries));
  result.pool = render::createCommandPool(device);
  result.period_ns = device.properties.limits.timestampPeriod;
}

void destroyGpuTimer(GpuTimer& timer, const render::Device& device) {
  if (timer.pool) vkDestroyCommandPool(device.device, timer.pool, nullptr);
  if (timer.queries) vkDestroyQueryPool(device.device, timer.queries, nullptr);
  timer = {};
}

double timeCommands(const GpuTimer& timer, const render::Device& device, const std::function<void(VkCommandBuffer)>& record) {
  render::submitAndWait(device, timer.pool, [&](VkCommandBuffer cmd) {
    vkCmdResetQueryPool(cmd, timer.queries, 0, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timer.queries, 0);
    record(cmd);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timer.queries, 1);
  });
  uint64_t t[2] = {0, 0};
  VK_CHECK(vkGetQueryPoolResults(device.device, timer.queries, 0, 2, sizeof(t), t, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  return static_cast<double>(t[1] - t[0]) * timer.period_ns * 1e-9;
}

double medianGpuSeconds(const GpuTimer& timer, const render::Device& device, int warmup, int runs,
                        const std::function<void(VkCommandBuffer)>& record) {
  for (int r = 0; r < warmup; ++r) timeCommands(timer, device, record);
  std::vector<double> seconds;
  for (int r = 0; r < runs; ++r) seconds.push_back(timeCommands(timer, device, record));
  return median(std::move(seconds));
}

}  // namespace meihua::bench
