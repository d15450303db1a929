// A small hand-made performance for the editor tests: three poles, an action and one
// pole-to-pole jump, keys on the pelvis and the left foot (times in seconds, 30 fps).
//
//   pelvis:     0.0  0.5  1.0  1.5(ballistic)  2.0  2.5
//   left_foot:  0.0       1.0  1.5(ballistic)  2.0  2.5
//   jump 0:     anticipate 1.0, takeoff 1.5, landing 2.0, recover 2.5, pole 1 -> pole 2
#pragma once

#include "ui/commands.h"

#include <filesystem>
#include <string>

namespace meihua::ui::test {

inline Key make_key(double t, glm::vec3 p, Interp interp = Interp::bezier, Ease e = Ease::ease_in_out()) {
  Key k;
  k.time = t;
  k.position = p;
  k.interp = interp;
  k.ease = e;
  k.poser = Poser::PT1;
  return k;
}

inline Performance make_test_performance() {
  Performance doc;
  doc.name = "editor test";
  doc.fps = 30.0;
  doc.g = 9.81;
  doc.poles = {{0, {0.0f, 0.0f}, 1.5f, 0.15f}, {1, {1.2f, 0.0f}, 1.5f, 0.15f}, {2, {2.4f, 0.0f}, 1.8f, 0.15f}};
  doc.start_left_pole = 0;
  doc.start_right_pole = 0;
  RoutineItem step;
  step.kind = RoutineItem::Kind::action;
  step.name = "AS4";
  step.left_pole = 1;
  step.right_pole = 1;
  RoutineItem jump;
  jump.kind = RoutineItem::Kind::jump;
  jump.name = "pole";
  jump.left_pole = 2;
  jump.right_pole = 2;
  jump.jump.v0 = 4.5f;
  doc.routine = {step, jump};
  auto& pelvis = doc.timeline.track(TrackId::pelvis).keys;
  pelvis = {make_key(0.0, {0.0f, 2.4f, 0.0f}), make_key(0.5, {0.6f, 2.3f, 0.0f}),
            make_key(1.0, {1.2f, 2.2f, 0.0f}), make_key(1.5, {1.2f, 2.3f, 0.0f}, Interp::ballistic),
            make_key(2.0, {2.4f, 2.6f, 0.0f}), make_key(2.5, {2.4f, 2.7f, 0.0f})};
  auto& foot = doc.timeline.track(TrackId::left_foot).keys;
  foot = {make_key(0.0, {0.0f, 1.5f, 0.0f}), make_key(1.0, {1.2f, 1.5f, 0.0f}),
          make_key(1.5, {1.2f, 1.5f, 0.0f}, Interp::ballistic), make_key(2.0, {2.4f, 1.8f, 0.0f}),
          make_key(2.5, {2.4f, 1.8f, 0.0f})};
  JumpSpan span;
  span.anticipate_start = 1.0;
  span.takeoff = 1.5;
  span.landing = 2.0;
  span.recover_end = 2.5;
  span.routine_index = 1;
  span.from_pole = 1;
  span.to_pole = 2;
  doc.timeline.jumps = {span};
  return doc;
}

inline EditorModel make_test_model() {
  EditorModel m;
  m.reset(make_test_performance(), "");
  return m;
}

inline std::vector<double> times(const EditorModel& m, TrackId t) {
  std::vector<double> out;
  for (const Key& k : m.doc.timeline.track(t).keys) out.push_back(k.time);
  return out;
}

// A fresh, empty folder under the build tree for file tests.
inline std::string scratch_dir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(MEIHUA_BINARY_DIR) / "test-scratch" / "ui" / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace meihua::ui::test
