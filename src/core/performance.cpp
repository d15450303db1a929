#include "core/performance.h"

namespace meihua {

Performance stage_of(const Performance& doc) {
  Performance stage;
  stage.fps = doc.fps;
  stage.g = doc.g;
  stage.poles = doc.poles;
  stage.start_left_pole = doc.start_left_pole;
  stage.start_right_pole = doc.start_right_pole;
  stage.start_yaw = doc.start_yaw;
  stage.tempo = doc.tempo;
  stage.exaggerate = doc.exaggerate;
  return stage;
}

}  // namespace meihua
