// Benching the editor: each timed frame's wall time, phases, GPU passes and ImGui
// geometry, and their statistics.
#include "ui/editor_window.h"

#include <algorithm>
#include <cmath>

namespace meihua::ui {

void record_bench_sample(Window& w, EditorRun& result, double frame_ms, const std::array<double, 6>& phase) {
  result.frame_ms.push_back(frame_ms);
  result.phase_ms.push_back(phase);
  result.ui_geometry.push_back({static_cast<double>(ImGui::GetIO().MetricsRenderVertices), static_cast<double>(ImGui::GetIO().MetricsRenderIndices)});
  if (!w.timestamps) return;
  uint64_t t[4] = {};
  VK_CHECK(vkGetQueryPoolResults(w.device.device, w.timestamps, 0, 4, sizeof(t), t, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double period_ms = w.device.properties.limits.timestampPeriod * 1e-6;
  result.gpu_ms.push_back({static_cast<double>(t[1] - t[0]) * period_ms, static_cast<double>(t[2] - t[1]) * period_ms,
                           static_cast<double>(t[3] - t[2]) * period_ms});
}

FrameStats frame_stats(std::vector<double> ms) {
  FrameStats s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(ms.size() - 1) + 0.5)))]; };
  s.median = at(0.5);
  s.p95 = at(0.95);
  double sum = 0.0;
  for (double v : ms) sum += v;
  s.mean = sum / static_cast<double>(ms.size());
  return s;
}

}  // namespace meihua::ui
