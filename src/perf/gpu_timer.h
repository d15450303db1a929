// meihua perf: the one GPU timer of the benchmarks. Timestamps around the
// commands one callback records, submitted and waited for (docs/lavapipe.md: timestamps
// work on lavapipe's one queue; the first dispatch of a pipeline compiles it, so time
// after warm-up runs).
#pragma once

#include "render/device.h"

#include <functional>
#include <vector>

namespace meihua::bench {

struct GpuTimer {
  VkQueryPool queries = VK_NULL_HANDLE;  // 2 timestamps
  VkCommandPool pool = VK_NULL_HANDLE;   // the timer's own command pool
  double period_ns = 1.0;                // timestampPeriod
};
// Needs a device whose queue supports timestamps (timestampComputeAndGraphics).
void createGpuTimer(GpuTimer& result, const render::Device& device);
void destroyGpuTimer(GpuTimer& timer, const render::Device& device);

// GPU seconds from before to after what `record` records, one submission.
double timeCommands(const GpuTimer& timer, const render::Device& device, const std::function<void(VkCommandBuffer)>& record);
// The median of `runs` such timings after `warmup` untimed ones.
double medianGpuSeconds(const GpuTimer& timer, const render::Device& device, int warmup, int runs,
                        const std::function<void(VkCommandBuffer)>& record);

}  // namespace meihua::bench
