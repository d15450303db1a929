// A lion-head gesture (HA1-HA5): the hand graph's plan, a key per poser for both hands.
#include "core/choreography/builder.h"

#include <algorithm>

namespace meihua::choreography_builder {

bool Builder::gesture(const RoutineItem& item) {
  if (!check_item_params(item)) return false;
  const ActionGraph& g = hand_graph();
  if (!g.find_action(item.name)) {
    return fail("unknown gesture (known: " + known_actions(g) + ")");
  }
  std::vector<int> nodes;
  Error err;
  if (!PlanJob{&g, prev_gesture_, item.name, &nodes, &err}.run()) return fail(err.message);
  // Phases by key: the first anticipates, the last reacts, those between act (the
  // accent: the last of the action); one key is all action, two: anticipation, action.
  std::vector<std::pair<int, const GraphPoser*>> keys;  // node, poser
  for (int n : nodes) {
    for (const GraphPoser& gp : g.nodes[static_cast<size_t>(n)].posers) keys.push_back({n, &gp});
  }
  auto phase_of = [&](size_t k) -> size_t {
    if (keys.size() <= 1) return 1;
    if (k == 0) return 0;
    if (keys.size() >= 3 && k + 1 == keys.size()) return 2;
    return 1;
  };
  std::array<double, 3> natural{};
  for (size_t k = 0; k < keys.size(); ++k) natural[phase_of(k)] += poser_duration(keys[k].second->poser);
  double t = std::max(hand_t_, body_t_);
  Phases ph;
  if (!plan_phases(item, t, natural, 0.0, &ph)) return false;
  cur_.start = t;
  size_t last_phase = 0;
  t += ph.pause[0];
  for (size_t k = 0; k < keys.size(); ++k) {
    const GraphNode& node = g.nodes[static_cast<size_t>(keys[k].first)];
    const GraphPoser& gp = *keys[k].second;
    PoserParams params = merged(item, node);
    amplify(node, params);
    const size_t phase = phase_of(k);
    for (size_t s = last_phase + 1; s <= phase; ++s) t += ph.pause[s];
    last_phase = std::max(last_phase, phase);
    const double key_t = t + poser_duration(gp.poser) * ph.scale[phase];
    const int group = groups_++;
    for (Side s : {Side::left, Side::right}) {
      PoserJob job;
      job.poser = gp.poser;
      job.side = gp.side.value_or(s);
      job.params = &params;
      job.time = key_t;
      if (!pose(job, t, nullptr, nullptr, Interp::bezier, group)) return false;
    }
    if (phase == 1) cur_.accent = key_t;
    t = key_t;
  }
  for (size_t s = last_phase + 1; s <= 2; ++s) t += ph.pause[s];
  t += ph.hold;
  hand_t_ = t;
  cur_.end = t;
  prev_gesture_ = item.name;
  return true;
}

}  // namespace meihua::choreography_builder
