// The stance-graph relaxation behind the planner's heuristic (planner.h).
#include "core/route/planner.h"

namespace meihua::route_detail {

// The relaxation (planner.h, "the stance graph"): its nodes, a grid of cells for the jump neighbours, and a
// Dijkstra from the goal for each round (one per via pole, the last to the goal).
void Planner::build_relaxation() {
  if (relax_built_) return;
  relax_built_ = true;
  add_relax_nodes();
  const RelaxCells cells = relax_cells();
  const size_t rounds = rq_.via.size() + 1;
  if (cells.checks * double(rounds) > 2.0e7 || double(relax_.size()) * double(rounds) > 4.0e6) return;
  const Cost inf{INFINITY, INFINITY};
  relax_h_.assign(rounds, std::vector<Cost>(relax_.size(), inf));
  for (size_t round = rounds; round-- > 0;) relax_round(round, rounds, cells);
}

// A node for every stance the search can stand on (one pole, or two near ones; twice for
// two poles: free and landed).
void Planner::add_relax_nodes() {
  const size_t n = stage_.poles.size();
  const double leg_ext = double(takeoff_ext_) * double(leg_length(sk_));
  relax_by_left_.assign(n, {});
  relax_by_right_.assign(n, {});
  auto feet_on = [&](int l, int r, float heading) {
    std::array<FootState, 2> feet;
    feet[0] = {pole(l).top(), heading, pole(l).id};
    feet[1] = {pole(r).top(), heading, pole(r).id};
    if (l == r) {
      const glm::vec3 off = rotate_yaw(heading, {spacing_ * 0.5f, 0.0f, 0.0f});
      feet[0].sole += off;
      feet[1].sole -= off;
    }
    return feet;
  };
  auto add = [&](int l, int r) {
    const Pole &pl = pole(l), &pr = pole(r);
    RelaxNode node;
    node.l = l;
    node.r = r;
    node.mid = 0.5f * (pl.ground + pr.ground);
    const double top = std::min(pl.height, pr.height);
    node.slack = double(std::max(pl.radius, pr.radius)) + (l == r ? double(spacing_) : 0.0) + 1e-3;
    node.take_off_max = top + lift_min_ + leg_ext + 1e-3;
    const bool two_poles = l != r && glm::length(pl.ground - pr.ground) >= 0.2f;
    if (l == r) {
      // One pole: the landing stance turns rigidly with the heading.
      if (const auto p1 = pelvis_over(feet_on(l, l, 0.0f), 0.0f, landing_ext_)) {
        node.landable = true;
        node.landing_min = double(p1->y) - 1e-3;
      }
    } else if (!two_poles) {
      node.landable = true;  // the heading is the take-off's: any
      node.landing_min = top + lift_min_;
    }
    auto push = [&](const RelaxNode& x) {
      const int k = static_cast<int>(relax_.size());
      relax_.push_back(x);
      relax_by_left_[static_cast<size_t>(x.l)].push_back(k);
      relax_by_right_[static_cast<size_t>(x.r)].push_back(k);
    };
    push(node);
    if (!two_poles) return;
    RelaxNode landed = node;
    landed.landed = true;
    landed.heading = pole_pair_heading(l, r);
    const glm::vec3 f = rotate_yaw(landed.heading, {0.0f, 0.0f, 1.0f});
    landed.fwd = {f.x, f.z};
    landed.slack = 1e-3;
    const auto feet = feet_on(l, r, landed.heading);
    const auto p1 = pelvis_over(feet, landed.heading, landing_ext_);
    if (!p1) return;  // no jump lands here
    landed.landable = true;
    landed.landing_min = double(p1->y) - 1e-3;
    if (const auto p0 = pelvis_over(feet, landed.heading, takeoff_ext_)) landed.take_off_max = double(p0->y) + 1e-3;
    push(landed);
  };
  for (size_t i = 0; i < n; ++i) {
    const int a = static_cast<int>(i);
    add(a, a);
    for (int b : near(a)) add(a, b);
  }
}

Planner::RelaxCells Planner::relax_cells() const {
  RelaxCells out;
  out.cell = std::max(0.5, relax_jump_reach());
  for (size_t k = 0; k < relax_.size(); ++k) {
    const auto [x, z] = out.of(relax_[k].mid);
    out.map[cell_key(x, z)].push_back(static_cast<int>(k));
  }
  for (const auto& [key, list] : out.map) {
    const int x = static_cast<int>(key >> 32), z = static_cast<int>(static_cast<int32_t>(key & 0xffffffff));
    double around = 0.0;
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = out.map.find(cell_key(x + dx, z + dz));
        if (it != out.map.end()) around += double(it->second.size());
      }
    }
    out.checks += around * double(list.size());
  }
  return out;
}

// One round of the relaxation: the cost to go from every node, from the nodes on this
// round's via pole (at the next round's costs) or, in the last round, from the goal.
void Planner::relax_round(size_t round, size_t rounds, const RelaxCells& cells) {
  const Cost step_edge = move_cost_of(false, c_min_step_);
  const Cost inf{INFINITY, INFINITY};
  using Item = std::pair<Cost, int>;
  auto later = [](const Item& x, const Item& y) { return y.first < x.first; };
  const int goal_l = pole_index(rq_.to.left), goal_r = pole_index(rq_.to.right);
  std::vector<Cost>& h = relax_h_[round];
  std::priority_queue<Item, std::vector<Item>, decltype(later)> queue(later);
  for (size_t k = 0; k < relax_.size(); ++k) {
    const RelaxNode& x = relax_[k];
    Cost c = inf;
    if (round + 1 == rounds) {
      if (x.l == goal_l && x.r == goal_r) c = Cost{};
    } else {
      // The nodes on this round's via pole, at the next round's distances.
      const int v = pole_index(rq_.via[round]);
      if (x.l == v || x.r == v) c = relax_h_[round + 1][k];
    }
    if (std::isfinite(c.primary)) {
      h[k] = c;
      queue.push({c, static_cast<int>(k)});
    }
  }
  std::vector<char> done(relax_.size(), 0);
  while (!queue.empty()) {
    // Not a structured binding: the lambda below uses c, and clang before 16 cannot
    // capture a binding.
    const Cost c = queue.top().first;
    const int k = queue.top().second;
    queue.pop();
    if (done[static_cast<size_t>(k)]) continue;
    done[static_cast<size_t>(k)] = 1;
    auto relax = [&](int j, const Cost& edge) {
      ++relaxations_;
      const Cost cj = c + edge;
      if (cj < h[static_cast<size_t>(j)]) {
        h[static_cast<size_t>(j)] = cj;
        queue.push({cj, j});
      }
    };
    const RelaxNode& y = relax_[static_cast<size_t>(k)];  // the node moved into
    if (!y.landed) {
      // Steps into y: the left foot moved (the right one stays) or the right one.
      for (int j : relax_by_right_[static_cast<size_t>(y.r)]) {
        if (j != k && !done[static_cast<size_t>(j)] && relax_[static_cast<size_t>(j)].l != y.l) relax(j, step_edge);
      }
      for (int j : relax_by_left_[static_cast<size_t>(y.l)]) {
        if (j != k && !done[static_cast<size_t>(j)] && relax_[static_cast<size_t>(j)].r != y.r) relax(j, step_edge);
      }
    }
    if (!y.landable) continue;
    relax_jumps_into(k, cells, done, relax);
  }
}

}  // namespace meihua::route_detail
