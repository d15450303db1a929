// A stance action (AS1-AS6): which foot moves to which pole and the heading at the end,
// the graph plan and its phases, then a key per planned poser.
#include "core/choreography/builder.h"

#include <fmt/format.h>

namespace meihua::choreography_builder {

bool Builder::action_step(const RoutineItem& item, const ActionGraph& g, ActionStep& a) {
  if (!g.find_action(item.name)) {
    return fail("unknown stance action (known: " + known_actions(g) + ")");
  }
  for (const auto& [kind, ja] : g.jumps) {
    if (ja == item.name) return fail("is a jump: write it as a jump item (\"" + kind + "\")");
  }
  const int left = item.left_pole >= 0 ? item.left_pole : st_.feet[0].pole;
  const int right = item.right_pole >= 0 ? item.right_pole : st_.feet[1].pole;
  const Pole* lp = pole_or_fail(left);
  const Pole* rp = lp ? pole_or_fail(right) : nullptr;
  if (!lp || !rp) return false;
  const bool left_moves = left != st_.feet[0].pole, right_moves = right != st_.feet[1].pole;
  if (item.name == "AS1" && (left_moves || right_moves)) return fail("AS1 (stand) keeps both feet where they are");
  if (item.name != "AS1") {
    if (left_moves && right_moves) return fail("moves both feet; use a jump to change both poles");
    if (!left_moves && !right_moves) return fail("needs a new pole for one foot (left_pole or right_pole)");
  }
  a.free = left_moves ? Side::left : Side::right;
  st_.support = item.name == "AS1" ? st_.support : other(a.free);
  a.target = perf_.find_pole(a.free == Side::left ? left : right);
  a.heading = action_heading(item, a.free, *a.target);
  return true;
}

float Builder::action_heading(const RoutineItem& item, Side free, const Pole& target) const {
  float heading = st_.yaw;
  if (item.params.count("heading")) {
    heading = deg_to_rad(item.params.at("heading"));
  } else if (item.name != "AS1") {
    FootState sup = st_.foot(st_.support);
    const glm::vec3 goal = sole_on_pole(target, free, sup, st_.yaw, poser_param(Poser::PF3, {}, "spacing"));
    const glm::vec3 l = free == Side::left ? goal : sup.sole, r = free == Side::left ? sup.sole : goal;
    if (auto h = heading_from_feet(l, r)) heading = *h;
  }
  return st_.yaw + remainder_turn(heading - st_.yaw);
}

std::vector<int> Builder::action_phase_of_nodes(const ActionGraph& g, const std::vector<int>& nodes) {
  std::vector<int> phase(nodes.size(), 1);
  int contact = -1, first_foot = -1;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const Poser p = g.nodes[static_cast<size_t>(nodes[i])].posers[0].poser;
    if (p == Poser::PF3) contact = static_cast<int>(i);
  }
  for (int i = 0; i < contact; ++i) {
    const Poser p = g.nodes[static_cast<size_t>(nodes[static_cast<size_t>(i)])].posers[0].poser;
    if (first_foot < 0 && (p == Poser::PF1 || p == Poser::PF2)) first_foot = i;
  }
  if (first_foot < 0) first_foot = contact;
  for (int i = 0; i < static_cast<int>(nodes.size()) && contact >= 0; ++i) {
    phase[static_cast<size_t>(i)] = i < first_foot ? 0 : i <= contact ? 1 : 2;
  }
  return phase;
}

void Builder::aim_action_job(PoserJob& job, const RoutineItem& item, const ActionStep& a, bool last_node, PoserParams& params) const {
  const Pole& target = *a.target;
  switch (job.poser) {
    case Poser::PT1:
      if (last_node) {
        params["shift"] = 0.0f;  // the end: pelvis to the middle of the next start
        job.target_yaw = a.heading;
      }
      break;
    case Poser::PT2:
    case Poser::PF2:
      if (item.name != "AS1") job.target_pole = target.id;
      break;
    case Poser::PT3:
      job.target_pole = target.id;
      job.target_yaw = a.heading;
      break;
    case Poser::PF1:
      if (st_.foot(a.free).pole == target.id) {
        // After the foot is placed: the support foot pivots to the new heading.
        job.side = st_.support;
        job.target = st_.foot(st_.support).sole;
        job.target_yaw = a.heading;
      } else {
        job.target_pole = target.id;
        job.target_yaw = a.heading;
      }
      break;
    case Poser::PF3:
      job.target_pole = target.id;
      job.target_yaw = a.heading;
      break;
    default:
      break;
  }
}

bool Builder::action(const RoutineItem& item) {
  if (!check_item_params(item)) return false;
  const ActionGraph& g = stance_graph();
  ActionStep a;
  if (!action_step(item, g, a)) return false;

  std::vector<int> nodes;
  Error err;
  if (!PlanJob{&g, prev_action_, item.name, &nodes, &err}.run()) return fail(err.message);
  // Phases: before the free foot moves (anticipation), up to its contact (action), after.
  const std::vector<int> phase = action_phase_of_nodes(g, nodes);
  std::array<double, 3> natural{};
  for (size_t i = 0; i < nodes.size(); ++i) {
    natural[static_cast<size_t>(phase[i])] += poser_duration(g.nodes[static_cast<size_t>(nodes[i])].posers[0].poser);
  }
  Phases ph;
  if (!plan_phases(item, body_t_, natural, 0.0, &ph)) return false;

  double t = body_t_;
  cur_.start = t;
  int last_phase = -1;
  for (size_t i = 0; i < nodes.size(); ++i) {
    const GraphNode& node = g.nodes[static_cast<size_t>(nodes[i])];
    PoserParams params = merged(item, node);
    amplify(node, params);
    const size_t k = static_cast<size_t>(phase[i]);
    for (int skipped = last_phase + 1; skipped <= phase[i]; ++skipped) t += ph.pause[static_cast<size_t>(skipped)];
    last_phase = phase[i];
    for (const GraphPoser& gp : node.posers) {
      PoserJob job;
      job.poser = gp.poser;
      job.side = gp.side;
      job.params = &params;
      job.time = t + poser_duration(gp.poser) * ph.scale[k];
      aim_action_job(job, item, a, i + 1 == nodes.size(), params);
      const glm::vec3 pelvis_before = st_.pelvis;
      if (!pose(job, t)) return false;
      if (gp.poser == Poser::PT2) check_crouch(pelvis_before, params, job.target_pole);
      if (gp.poser == Poser::PF3) {
        cur_.accent = job.time;
        cur_.contacts.push_back(job.time);
      }
      t = job.time;
    }
  }
  for (int skipped = last_phase + 1; skipped <= 2; ++skipped) t += ph.pause[static_cast<size_t>(skipped)];
  t += ph.hold;
  body_t_ = t;
  cur_.end = t;
  prev_action_ = item.name;
  return true;
}

}  // namespace meihua::choreography_builder
