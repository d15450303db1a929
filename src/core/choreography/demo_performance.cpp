#include "core/choreography/demo_performance.h"

#include "core/check.h"
#include "core/choreography/choreography.h"

#include <algorithm>
#include <initializer_list>
#include <iterator>
#include <map>
#include <utility>

namespace meihua {
namespace {

struct PoleSpec {
  int id;
  float x, z, height;
};

// The stage, front (z = 0) to back. Zone A: a two-row ladder rising from 1.2 m;
// zone B: a triangle for the triangle steps; zone C: tall poles reached by jumps.
constexpr PoleSpec kStage[] = {
    // Zone A: rows 0.7 m apart, 0.65 m between ranks.
    {0, -0.35f, 0.00f, 1.20f}, {1, 0.35f, 0.00f, 1.25f},
    {2, -0.35f, 0.65f, 1.35f}, {3, 0.35f, 0.65f, 1.40f},
    {4, -0.35f, 1.30f, 1.50f}, {5, 0.35f, 1.30f, 1.45f},
    {6, -1.05f, 1.30f, 1.55f},
    // Zone B: the jump lands on 7 and 8; 7, 8 and 9 make the triangle.
    {7, -0.35f, 2.60f, 1.75f}, {8, -1.05f, 2.60f, 1.70f}, {9, -0.70f, 3.25f, 1.85f},
    {10, -1.55f, 3.35f, 1.80f},
    // Zone C: tall poles.
    {11, -0.70f, 4.60f, 2.20f},
    {12, 0.10f, 5.35f, 2.45f}, {13, 0.85f, 5.35f, 2.40f},
    {14, 1.20f, 6.80f, 2.00f}, {15, 1.95f, 6.80f, 2.05f},
    {16, 1.55f, 7.55f, 2.25f},
    {17, 0.00f, 7.40f, 1.60f}, {18, -0.70f, 7.40f, 1.65f},
    {19, 0.05f, 8.05f, 1.45f}, {20, -0.65f, 8.05f, 1.35f},
};

RoutineItem action(const char* name, int left = -1, int right = -1,
                   std::initializer_list<std::pair<const char*, float>> params = {}) {
  RoutineItem it;
  it.kind = RoutineItem::Kind::action;
  it.name = name;
  it.left_pole = left;
  it.right_pole = right;
  for (const auto& [k, v] : params) it.params[k] = v;
  return it;
}

RoutineItem jump(const char* kind, int left, int right, float v0, bool high_arc = false,
                 std::initializer_list<std::pair<const char*, float>> params = {}) {
  RoutineItem it = action(kind, left, right, params);
  it.kind = RoutineItem::Kind::jump;
  it.jump.v0 = v0;
  it.jump.high_arc = high_arc;
  return it;
}

RoutineItem gesture(const char* name, std::initializer_list<std::pair<const char*, float>> params = {}) {
  RoutineItem it = action(name, -1, -1, params);
  it.kind = RoutineItem::Kind::gesture;
  return it;
}

}  // namespace

Performance make_demo_routine() {
  Performance p;
  p.name = "demo: plum-blossom poles";
  p.fps = 30.0;
  p.g = 9.81;
  for (const PoleSpec& s : kStage) {
    Pole pole;
    pole.id = s.id;
    pole.ground = {s.x, s.z};
    pole.height = s.height;
    pole.radius = 0.15f;
    p.poles.push_back(pole);
  }
  p.start_left_pole = 1;
  p.start_right_pole = 0;
  p.start_yaw = 0.0f;
  p.routine = {
      gesture("HA2"),
      action("AS1"),
      action("AS2", -1, 2),
      action("AS2", 3, -1),
      gesture("HA3"),
      action("AS2", -1, 4),
      action("AS2", 5, -1, {{"lift", 0.36f}}),
      gesture("HA4"),
      action("AS5", 4, -1),
      action("AS5", -1, 6),
      jump("standing", 7, 8, 4.6f),
      gesture("HA5"),
      action("AS4", -1, 9),
      action("AS4", 8, -1),
      action("AS4", -1, 7),
      gesture("HA3", {{"swing", 0.18f}}),
      action("AS6", -1, 10),
      jump("pole", 11, 11, 4.8f),
      gesture("HA2"),
      jump("pole", 13, 12, 4.6f, true),
      action("AS1", -1, -1, {{"depth", 0.16f}}),
      jump("pole", 15, 14, 5.2f),
      gesture("HA4"),
      jump("standing", 16, 16, 3.5f),
      jump("pole", 17, 18, 5.0f, true),
      gesture("HA5"),
      action("AS2", 19, -1),
      action("AS2", -1, 20),
      action("AS3", 17, -1),
      gesture("HA3"),
      action("AS1"),
  };
  return p;
}

Performance make_demo_performance() {
  Performance p = make_demo_routine();
  const std::optional<Error> err = generate_timeline(p);
  MEIHUA_CHECK(!err, "the demo performance does not generate: " + message_of(err) +
                         "; an edit of data/*_graph.json, data/poser_params.json or the demo routine broke it "
                         "(tests/core/demo_performance_tests.cc says how)");
  return p;
}

std::optional<Error> lengthen_demo(Performance& demo, size_t min_keys) {
  const auto item = [](RoutineItem::Kind kind, const char* name, std::map<std::string, float> params = {}) {
    RoutineItem r;
    r.kind = kind;
    r.name = name;
    r.params = std::move(params);
    return r;
  };
  using K = RoutineItem::Kind;
  // Stances and gestures run on their own clocks (the stance graph moves the feet and the
  // pelvis, the hand graph the lion head), so the cycle holds two stance changes for each
  // gesture: both end at about the same time.
  const RoutineItem cycle[] = {item(K::gesture, "HA2"), item(K::action, "AS1", {{"depth", 0.16f}}), item(K::action, "AS1"),
                               item(K::gesture, "HA3"), item(K::action, "AS1", {{"depth", 0.12f}}), item(K::action, "AS1"),
                               item(K::gesture, "HA4"), item(K::action, "AS1", {{"depth", 0.16f}}), item(K::action, "AS1"),
                               item(K::gesture, "HA5"), item(K::action, "AS1", {{"depth", 0.12f}}), item(K::action, "AS1")};
  while (demo.timeline.key_count() < min_keys) {
    // Add a batch sized from the keys each item has added so far, then regenerate.
    const size_t have = demo.timeline.key_count();
    const size_t per_item = std::max<size_t>(1, have / std::max<size_t>(1, demo.routine.size()));
    const size_t batch = std::max<size_t>(6, (min_keys - have) / per_item + 1);
    for (size_t i = 0; i < batch; ++i) demo.routine.push_back(cycle[(demo.routine.size() + i) % std::size(cycle)]);
    if (auto error = generate_timeline(demo)) {
      return "the lengthened routine does not generate: " + error->message;
    }
    if (demo.timeline.key_count() <= have) return std::string("the lengthened routine adds no keys");
  }
  return std::nullopt;
}

}  // namespace meihua
