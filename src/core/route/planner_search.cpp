// The planner's A* run, its failure messages and the plan it returns (planner.h).
#include "core/route/planner.h"

namespace meihua::route_detail {

// Why the search found no route (it ran out of moves): the next pole it had to reach and
// the gap to it, in r.error and r.gap.
void Planner::explain_no_route(RouteResult& r, const std::unordered_set<int>& reached, size_t budget) {
  const int goal_l = pole_index(rq_.to.left);
  const int n_via = static_cast<int>(rq_.via.size());
  // The longest step generated that passes the reach check too (for the message).
  std::sort(steps_.begin(), steps_.end(), [](const StepTaken& a, const StepTaken& b) { return a.length > b.length; });
  for (const StepTaken& st : steps_) {
    const Node& from = nodes_[static_cast<size_t>(st.parent)];
    ChoreographyState s = from.state;
    from.tail.load(work_);
    if (generate(st.move, from.depth, s, work_, true)) {
      longest_step_ = st.length;
      break;
    }
  }
  const int target = goal_l;
  int next_target = target;
  // The next pole the route had to reach: the first via not passed by any state, else the goal.
  int most_via = 0;
  for (const Node& n : nodes_) most_via = std::max(most_via, n.via);
  if (most_via < n_via) next_target = pole_index(rq_.via[static_cast<size_t>(most_via)]);
  RouteGap gap = find_gap(reached, next_target);
  r.gap = gap;
  const std::string to_text = rq_.to.left == rq_.to.right ? "pole " + std::to_string(rq_.to.left)
                                                          : "poles " + std::to_string(rq_.to.left) + " and " +
                                                                std::to_string(rq_.to.right);
  std::string msg = "no route to " + to_text;
  if (most_via < n_via) msg += " through pole " + std::to_string(rq_.via[static_cast<size_t>(most_via)]);
  if (r.expanded >= budget) msg += fmt::format(" within {:g} states", double(rq_.max_expansions));
  if (std::isfinite(gap.least_v0) && gap.least_v0 <= rq_.max_v0 + 1e-9) {
    // Its own numbers say a jump could cross: no claim that it cannot, only what was found.
    msg += fmt::format(": no move from the poles reached onto pole {} generated (nearest from pole {}, distance "
                       "{:.2f} m, rise {:.2f} m: a jump needs v0 {:.2f} m/s, within --max-v0 {:.2f}, but no jump "
                       "there generated)",
                       gap.to_pole, gap.from_pole, gap.distance, gap.rise, gap.least_v0, rq_.max_v0);
  } else if (std::isfinite(gap.least_v0)) {
    msg += ": the gap from pole " + std::to_string(gap.from_pole) + " to pole " + std::to_string(gap.to_pole) +
           fmt::format(" (distance {:.2f} m, rise {:.2f} m) cannot be crossed: a jump needs v0 {:.2f} m/s (--max-v0 {:.2f})",
               gap.distance, gap.rise, gap.least_v0, rq_.max_v0) +
           fmt::format(", a step a reach of {:.2f} m (the longest step here reached {:.2f} m)", gap.distance, gap.longest_step);
  } else {
    msg += ": every pole towards it was reached, but no stance on the goal poles works (they may be too far "
           "apart to stand on, or the feet would cross)";
  }
  r.error = msg;
}

// The search stopped at a bound: says so, after how many states (and, once plan_route
// fills it in, how long), and makes no claim about a gap.
void Planner::explain_gave_up(RouteResult& r, bool out_of_memory) const {
  r.gave_up = true;
  const std::string to_text = rq_.to.left == rq_.to.right ? "pole " + std::to_string(rq_.to.left)
                                                          : "poles " + std::to_string(rq_.to.left) + " and " +
                                                                std::to_string(rq_.to.right);
  // (kSecondsMark becomes the time searched, which plan_route knows.)
  r.error = "no route to " + to_text + " found: the search gave up after " + std::to_string(spent_ + r.expanded) +
            " states and " + kSecondsMark + " (" +
            (out_of_memory ? fmt::format("its memory bound, about {} MB", rq_.max_search_bytes >> 20)
                           : fmt::format("its bound of {} states", rq_.max_expansions)) +
            "); a route may still exist: add --via poles on the way, or plan from nearer";
}

// The plan that ends at node `goal_node`: its moves (and what a later run needs to ban
// one of them) into r.
void Planner::collect_plan(int goal_node, RouteResult& r) {
  std::vector<int> chain;
  for (int n = goal_node; n > 0; n = nodes_[static_cast<size_t>(n)].parent) chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  plan_parents_.clear();
  plan_signatures_.clear();
  for (int n : chain) {
    const Node& node = nodes_[static_cast<size_t>(n)];
    plan_parents_.push_back(nodes_[static_cast<size_t>(node.parent)].key);
    plan_signatures_.push_back(signature(node.move));
    r.moves.push_back({item_of(node.move), node.move.duration});
    r.duration += node.move.duration;
  }
  r.cost = nodes_[static_cast<size_t>(goal_node)].g.primary;
}

// What every run starts from: no states, the start yaw and the relaxation.
void Planner::reset_search() {
  nodes_.clear();
  nodes_.reserve(1024);
  steps_.clear();
  longest_step_ = 0.0;
  retry_ = false;
  compute_start_yaw();
  build_relaxation();
  scratch_.fps = stage_.fps;
  scratch_.g = stage_.g;
}

RouteResult Planner::run() {
  RouteResult r;
  if (check_request(r)) return r;
  reset_search();
  Node root;
  std::string why;
  if (!start(&root.state, &work_, &why)) {
    r.bad_request = true;
    r.error = why;
    return r;
  }
  root.tail.store(work_);
  root.via = advance_via(pole_index(root.state.pose.feet[0].pole), pole_index(root.state.pose.feet[1].pole), 0);
  root.depth = static_cast<int>(rq_.prefix.size());
  root.key = key_of(root.state, root.via);
  const int goal_l = pole_index(rq_.to.left), goal_r = pole_index(rq_.to.right);
  const int n_via = static_cast<int>(rq_.via.size());
  KeyMap closed;
  std::priority_queue<Entry> open;
  uint64_t seq = 0;
  std::unordered_set<int> reached;
  int goal_node = -1;

  auto expand = [&](int n) {
    ++r.expanded;
    const Node& node = nodes_[static_cast<size_t>(n)];
    const Cost g = node.g;
    const int via = node.via;
    reached.insert(pole_index(node.state.pose.feet[0].pole));
    reached.insert(pole_index(node.state.pose.feet[1].pole));
    enumerate(node.state, via, [&](const Move& m, uint64_t key, const glm::vec2& mid) {
      if (closed.contains(key)) return;
      Entry e;
      e.g = g + move_cost(m);
      e.move = m;
      e.parent = n;
      e.via = advance_via(m.left, m.right, via);
      e.key = key;
      e.f = e.g + heuristic(m, mid, e.via);
      e.seq = seq++;
      open.push(e);
    });
  };

  // Queues the jump of `e` again with the arc of `variant` in place of its own, the
  // entry's costs moved by the difference.
  auto requeue_jump = [&](const Entry& e, int variant) {
    const Node& from = nodes_[static_cast<size_t>(e.parent)];
    const auto m = jump_move(from.state.pose, e.move.left, e.move.right, variant);
    if (!m) return;
    const Cost old_cost = move_cost(e.move), new_cost = move_cost(*m);
    Entry again = e;
    again.move = *m;
    again.g = Cost{e.g.primary - old_cost.primary + new_cost.primary, e.g.time - old_cost.time + new_cost.time};
    again.f = Cost{e.f.primary - old_cost.primary + new_cost.primary, e.f.time - old_cost.time + new_cost.time};
    again.seq = seq++;
    open.push(again);
  };

  auto is_goal = [&](const Node& node) {
    return node.via == n_via && pole_index(node.state.pose.feet[0].pole) == goal_l &&
           pole_index(node.state.pose.feet[1].pole) == goal_r;
  };

  nodes_.push_back(std::move(root));
  closed.insert(nodes_[0].key, 0);
  if (is_goal(nodes_[0])) {
    goal_node = 0;
  } else {
    expand(0);
  }
  const size_t budget = rq_.max_expansions > spent_ ? rq_.max_expansions - spent_ : 0;
  // What the search holds: the states kept and the queue (their fixed sizes; the queue's
  // storage may be up to twice its entries while it grows).
  auto search_bytes = [&] { return nodes_.size() * sizeof(Node) + 2 * open.size() * sizeof(Entry) + closed.size() * 16; };
  bool out_of_memory = false;
  while (goal_node < 0 && !open.empty() && r.expanded < budget) {
    if ((r.expanded & 63) == 0 && search_bytes() > rq_.max_search_bytes) {
      out_of_memory = true;
      break;
    }
    Entry e = open.top();
    open.pop();
    if (closed.contains(e.key)) continue;  // reached already, at no more cost
    const Node& parent = nodes_[static_cast<size_t>(e.parent)];
    if (e.move.jump && e.move.variant == kArcPending) {
      // Choose the arc now and queue the move again at its real cost.
      requeue_jump(e, 0);
      continue;
    }
    Node child;
    child.state = parent.state;
    parent.tail.load(work_);
    child.parent = e.parent;
    child.move = e.move;
    child.g = e.g;
    child.depth = parent.depth + 1;
    child.via = e.via;
    const bool banned = !banned_.empty() && banned_.count({parent.key, signature(e.move)});
    if (banned || !generate(e.move, parent.depth, child.state, work_, eager_reach_)) {
      // The fastest arc does not generate: try the one halfway to the least V0.
      if (e.move.jump && e.move.variant == 0) requeue_jump(e, 1);
      continue;
    }
    child.tail.store(work_);
    child.key = key_of(child.state, child.via);
    if (closed.contains(child.key)) continue;
    if (!e.move.jump) {
      const glm::vec2 sup = e.move.left == pole_index(parent.state.pose.feet[0].pole) ? pole(e.move.left).ground
                                                                                     : pole(e.move.right).ground;
      const glm::vec2 to = e.move.left == pole_index(parent.state.pose.feet[0].pole) ? pole(e.move.right).ground
                                                                                    : pole(e.move.left).ground;
      steps_.push_back({glm::length(to - sup), e.parent, e.move});
    }
    const int index = static_cast<int>(nodes_.size());
    closed.insert(child.key, index);
    nodes_.push_back(std::move(child));
    if (is_goal(nodes_.back())) {
      goal_node = index;
      break;
    }
    expand(index);
  }
  r.generated = generated_;
  if (goal_node < 0 && (out_of_memory || (r.expanded >= budget && !open.empty()))) {
    explain_gave_up(r, out_of_memory);
    return r;
  }
  if (goal_node < 0) {
    explain_no_route(r, reached, budget);
    return r;
  }
  if (!check_plan_reach(goal_node)) {
    // Moves that pass the cheap checks and fail the reach check do occur here: check
    // every move from now on rather than search again for each one.
    retry_ = true;
    eager_reach_ = true;
    return r;
  }
  collect_plan(goal_node, r);
  r.feasible = true;
  return r;
}

std::vector<RouteCandidate> Planner::candidates(const std::vector<RoutineItem>& routine) {
  std::vector<RouteCandidate> out;
  RouteResult r;
  if (check_request(r)) return out;
  compute_start_yaw();
  scratch_.fps = stage_.fps;
  scratch_.g = stage_.g;
  ChoreographyState s;
  Timeline tail;
  std::string why;
  exact_arcs_ = true;
  if (!start(&s, &tail, &why)) return out;
  for (size_t i = 0; i < routine.size(); ++i) {
    if (generate_item(stage_, routine[i], static_cast<int>(rq_.prefix.size() + i), sk_, s, tail)) return out;
    trim(tail);
  }
  enumerate(s, 0, [&](const Move& m, uint64_t, const glm::vec2&) {
    out.push_back({{item_of(m), m.duration}, 0});
    if (m.jump) {
      if (const auto m1 = jump_move(s.pose, m.left, m.right, 1)) out.push_back({{item_of(*m1), m1->duration}, 1});
    }
  });
  return out;
}

}  // namespace meihua::route_detail
