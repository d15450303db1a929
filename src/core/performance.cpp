#include "core/performance.h"

#include <tuple>

namespace meihua {

Performance stage_of(const Performance& doc) {
  constexpr auto stage_fields = [](auto& p) {
    return std::tie(p.fps, p.g, p.poles, p.start_left_pole, p.start_right_pole, p.start_yaw, p.tempo, p.exaggerate);
  };
  Performance stage;
  stage_fields(stage) = stage_fields(doc);
  return stage;
}

}  // namespace meihua
