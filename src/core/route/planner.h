// meihua core, private to src/core/route/: the route planner's search (route.h says
// what it plans and how). The pieces:
//   planner.h             the search's types (costs, moves, states, the open list's
//                         entries, the closed map) and the Planner class: the request's
//                         tables, the move enumeration and generation, the heuristic;
//   planner_relaxation.cpp  the stance-graph relaxation behind the heuristic;
//   planner_search.cpp    the A* run, its failure messages and the plan it returns;
//   route.cpp             the public API: one search or the legs between via poles, the
//                         IK check of a plan, the plan as a performance.
#pragma once
#include "core/route/route.h"

#include "core/choreography/action_graph.h"
#include "core/choreography/choreography.h"
#include "core/choreography/jump.h"
#include "core/choreography/posers.h"
#include "core/anim/sampler.h"
#include "core/anim/transform.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <queue>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace meihua::route_detail {

constexpr float kDeg = kPi / 180.0f;
constexpr int kActionCount = 7;  // AS1..AS7: index 0..6
constexpr double kTie = 1e-9;

// x less the nearest whole number of turns: in [-pi, pi] (std::remainder without the
// library call, which the planner makes for every candidate move).
inline float wrap_pi(float x) {
  constexpr float turn = 2.0f * kPi;
  const float k = x / turn;
  return x - turn * static_cast<float>(static_cast<long>(k + (k >= 0.0f ? 0.5f : -0.5f)));
}

inline std::string action_id(int index) { return "AS" + std::to_string(index + 1); }
inline int action_index(std::string_view id) {
  if (id.size() == 3 && id[0] == 'A' && id[1] == 'S' && id[2] >= '1' && id[2] <= '7') return id[2] - '1';
  return 0;
}

// Lexicographic cost: the measure asked for, then time.
// Stands for the seconds searched in a message (filled in by plan_route).
constexpr const char* kSecondsMark = "\x01seconds\x01";

struct Cost {
  double primary = 0.0, time = 0.0;
  Cost operator+(const Cost& o) const { return {primary + o.primary, time + o.time}; }
  bool operator<(const Cost& o) const {
    if (primary < o.primary - kTie) return true;
    if (primary > o.primary + kTie) return false;
    return time < o.time - kTie;
  }
};

struct Move {
  bool jump = false;
  uint8_t kind = 0;      // action index (1..5: AS2..AS6) for steps
  uint8_t variant = 0;   // jump arc variant
  int left = -1, right = -1;  // pole indices after the move
  float v0 = 0.0f;
  bool high_arc = false;
  double distance = 0.0;  // jump R (for the name)
  double duration = 0.0;
};

// The last key of each track so far: all that generate_item reads of the keys before an
// item. Kept by value, so that states copy without allocating.
struct LastKeys {
  std::array<Key, kTrackCount> key{};
  std::array<bool, kTrackCount> has{};
  void load(Timeline& tl) const {
    for (size_t t = 0; t < tl.tracks.size(); ++t) {
      tl.tracks[t].keys.clear();
      if (has[t]) tl.tracks[t].keys.push_back(key[t]);
    }
    tl.jumps.clear();
  }
  void store(Timeline& tl) {  // takes the keys out of tl
    for (size_t t = 0; t < tl.tracks.size(); ++t) {
      has[t] = !tl.tracks[t].keys.empty();
      if (has[t]) {
        key[t] = std::move(tl.tracks[t].keys.back());
        key[t].params.clear();
      }
    }
  }
};

struct Node {
  uint64_t key = 0;
  int parent = -1;
  Move move;
  Cost g;
  int depth = 0;
  int via = 0;
  ChoreographyState state;
  LastKeys tail;
};

struct Entry {
  Cost f, g;
  int parent = -1;
  Move move;
  int via = 0;
  uint64_t key = 0;  // the state the move is expected to reach
  uint64_t seq = 0;
  bool operator<(const Entry& o) const {  // for std::priority_queue: the smallest f on top
    if (o.f < f) return true;
    if (f < o.f) return false;
    if (g < o.g) return true;  // equal f: the deeper entry first
    if (o.g < g) return false;
    return seq > o.seq;
  }
};

// The stance actions a step may use, after each previous action: their default
// durations (-1: the graph plans no such action), whether the plan pivots the support
// foot (PF1.pivot), and the classes of previous actions that plan every action alike.
struct StepTables {
  double cost[kActionCount][kActionCount]{};
  bool pivot[kActionCount][kActionCount]{};
  int class_of[kActionCount]{};
};
inline StepTables step_tables() {
  StepTables t;
  const ActionGraph& g = stance_graph();
  std::array<std::vector<std::vector<int>>, kActionCount> plans;
  for (int p = 0; p < kActionCount; ++p) {
    plans[p].resize(kActionCount);
    for (int a = 1; a <= 5; ++a) {
      std::vector<int> nodes;
      if (PlanJob{&g, action_id(p), action_id(a), &nodes, nullptr}.run()) plans[p][a] = nodes;
      t.cost[p][a] = default_action_duration(action_id(p), action_id(a));
      for (int n : nodes) t.pivot[p][a] = t.pivot[p][a] || g.nodes[static_cast<size_t>(n)].id == "PF1.pivot";
    }
  }
  for (int p = 0; p < kActionCount; ++p) {
    t.class_of[p] = p;
    for (int q = 0; q < p; ++q) {
      if (plans[q] == plans[p]) {
        t.class_of[p] = t.class_of[q];
        break;
      }
    }
  }
  return t;
}

// The closed set: state key -> node, open addressing with linear probing (keys are
// never ~0: a pole index is below 65535).
class KeyMap {
 public:
  KeyMap() : slots_(1024, Slot{kEmpty, -1}) {}
  int find(uint64_t key) const {
    for (size_t i = hash(key) & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1)) {
      if (slots_[i].key == key) return slots_[i].value;
      if (slots_[i].key == kEmpty) return -1;
    }
  }
  bool contains(uint64_t key) const { return find(key) >= 0; }
  size_t size() const { return size_; }
  void insert(uint64_t key, int value) {
    if (2 * (size_ + 1) > slots_.size()) grow();
    place(key, value);
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};
  struct Slot {
    uint64_t key;
    int value;
  };
  static size_t hash(uint64_t k) {
    k ^= k >> 33;
    k *= 0xff51afd7ed558ccdull;
    k ^= k >> 33;
    return static_cast<size_t>(k);
  }
  void place(uint64_t key, int value) {
    size_t i = hash(key) & (slots_.size() - 1);
    while (slots_[i].key != kEmpty && slots_[i].key != key) i = (i + 1) & (slots_.size() - 1);
    if (slots_[i].key == kEmpty) ++size_;
    slots_[i] = {key, value};
  }
  void grow() {
    std::vector<Slot> old(2 * slots_.size(), Slot{kEmpty, -1});
    old.swap(slots_);
    size_ = 0;
    for (const Slot& s : old) {
      if (s.key != kEmpty) place(s.key, s.value);
    }
  }
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

// The landing pelvis of a jump onto two poles: the poles fix the heading up to whole
// turns, and the pelvis does not depend on the turn count.
// On one pole the landing stance turns rigidly with the heading: its pelvis is the same
// at every heading. `raw` is the heading the poles give (two poles at least 0.2 m apart).
struct LandingCache {
  bool valid = false, ok = false;
  float heading = 0.0f;
  glm::vec3 p1{0.0f};
  bool two_poles = false;
  float raw = 0.0f;
};

class Planner {
 public:
  explicit Planner(const RouteRequest& rq) : rq_(rq), stage_(*rq.stage) {
    for (size_t i = 0; i < stage_.poles.size(); ++i) index_[stage_.poles[i].id] = static_cast<int>(i);
    hmin_ = 1e9f;
    hmax_ = -1e9f;
    for (const Pole& p : stage_.poles) hmin_ = std::min(hmin_, p.height), hmax_ = std::max(hmax_, p.height);
    // Spatial hash: 1 m cells.
    for (size_t i = 0; i < stage_.poles.size(); ++i) cells_[cell_of(stage_.poles[i].ground)].push_back(static_cast<int>(i));
    near_.resize(stage_.poles.size());
    for (size_t i = 0; i < stage_.poles.size(); ++i) {
      radius_max_ = std::max(radius_max_, stage_.poles[i].radius);
      for_poles_within(stage_.poles[i].ground, kRouteStanceWidth, [&](int j) {
        if (j != static_cast<int>(i)) near_[i].push_back(j);
      });
      std::sort(near_[i].begin(), near_[i].end());
    }
    near_base_.resize(stage_.poles.size() + 1, 0);
    for (size_t i = 0; i < stage_.poles.size(); ++i) near_base_[i + 1] = near_base_[i] + near_[i].size();
    landing_cache_.resize(near_base_.back());
    for (size_t i = 0; i < stage_.poles.size(); ++i) {
      for (size_t k = 0; k < near_[i].size(); ++k) {
        LandingCache& c = landing_cache_[near_base_[i] + k];
        const int a = static_cast<int>(i), b = near_[i][k];
        c.two_poles = glm::length(pole(a).ground - pole(b).ground) >= 0.2f;
        if (c.two_poles) c.raw = pole_pair_heading(a, b);
      }
    }
    one_pole_cache_.resize(stage_.poles.size());
    const PoserParams none;
    spacing_ = poser_param(Poser::PF3, none, "spacing");
    stand_ext_ = poser_param(Poser::PT1, none, "extension");
    free_ext_ = poser_param(Poser::PT1, none, "free_extension");
    for (const ChoreographyParam& c : choreography_params()) {
      if (c.name == "takeoff_extension") takeoff_ext_ = c.value;
      if (c.name == "landing_extension") landing_ext_ = c.value;
    }
    // Step plans and durations by (previous action, action) and the classes of previous
    // actions: they depend on the shipped stance graph alone, so they are worked out once.
    static const StepTables tables = step_tables();
    std::copy(&tables.cost[0][0], &tables.cost[0][0] + kActionCount * kActionCount, &step_cost_[0][0]);
    std::copy(&tables.pivot[0][0], &tables.pivot[0][0] + kActionCount * kActionCount, &pivot_[0][0]);
    std::copy(tables.class_of, tables.class_of + kActionCount, class_);
    jump_fixed_ = default_jump_duration(0.0);
    c_min_step_ = INFINITY;
    for (int p = 0; p < kActionCount; ++p) {
      for (int a = 1; a <= 5; ++a) {
        if (step_cost_[p][a] > 0) c_min_step_ = std::min(c_min_step_, step_cost_[p][a]);
      }
    }
    c_min_ = std::min(jump_fixed_, c_min_step_);
    // The longest a stance's midpoint can travel in one move: a step at most the stance
    // width plus the shared-pole offset; a jump its R, bounded by the projectile's reach
    // from the highest take-off pelvis to the lowest landing pelvis.
    const float L = leg_length(sk_);
    // Pelvis heights: at least the ankle's less the hip's offset above the lowest top,
    // at most that plus the leg at take-off extension above the highest.
    lift_min_ = -sk_.sole_offset().y - (sk_.bind_position(joint::left_hip).y - sk_.bind_position(joint::pelvis).y);
    const double dh_min = double(hmin_) - double(hmax_) - takeoff_ext_ * L;
    const double v0 = rq_.max_v0, gg = stage_.g;
    r_max_ = v0 / gg * std::sqrt(std::max(0.0, v0 * v0 - 2.0 * gg * dh_min));
    step_mid_ = kRouteStanceWidth + 0.1;
  }

  RouteResult run();
  std::vector<RouteCandidate> candidates(const std::vector<RoutineItem>& routine);

 private:
  const RouteRequest& rq_;
  const Performance& stage_;
  Skeleton sk_;
  std::unordered_map<int, int> index_;
  std::unordered_map<int64_t, std::vector<int>> cells_;
  std::vector<std::vector<int>> near_;  // pole index -> the other poles within the stance width, sorted
  float radius_max_ = 0.0f;             // the widest pole top's radius
  std::vector<size_t> near_base_;       // ordered pole pairs (a, near(a)[k]) are numbered near_base_[a] + k
  mutable std::vector<LandingCache> landing_cache_;  // by ordered pole pair
  mutable std::vector<LandingCache> one_pole_cache_;  // by pole
  float hmin_ = 0, hmax_ = 0, spacing_ = 0.13f, stand_ext_ = 0.88f, free_ext_ = 0.95f;
  float takeoff_ext_ = 0.95f, landing_ext_ = 0.8f;
  double step_cost_[kActionCount][kActionCount]{};
  bool pivot_[kActionCount][kActionCount]{};
  int class_[kActionCount]{};
  double jump_fixed_ = 0, c_min_ = 0, c_min_step_ = 0, r_max_ = 0, step_mid_ = 0;
  double lift_min_ = 0;  // the pelvis stands at least this far above the lower sole
  float start_yaw_ = 0.0f;
  bool exact_arcs_ = false;  // enumerate() picks arcs at once (candidates()) or lazily (run())
  static constexpr uint8_t kArcPending = 255;
  Performance scratch_;  // fps, g and a tail timeline for the reach check
  double longest_step_ = 0.0;
  size_t generated_ = 0;

  const Pole& pole(int index) const { return stage_.poles[static_cast<size_t>(index)]; }
  static int64_t cell_key(int x, int z) { return (int64_t(x) << 32) ^ int64_t(uint32_t(z)); }
  static int64_t cell_of(const glm::vec2& p) {
    return cell_key(static_cast<int>(std::floor(p.x)), static_cast<int>(std::floor(p.y)));
  }
  template <class F>
  void for_poles_within(const glm::vec2& at, double radius, F&& f) const {
    const int x0 = static_cast<int>(std::floor(at.x - radius)), x1 = static_cast<int>(std::floor(at.x + radius));
    const int z0 = static_cast<int>(std::floor(at.y - radius)), z1 = static_cast<int>(std::floor(at.y + radius));
    const float r2 = static_cast<float>(radius * radius);
    for (int x = x0; x <= x1; ++x) {
      for (int z = z0; z <= z1; ++z) {
        const auto it = cells_.find(cell_key(x, z));
        if (it == cells_.end()) continue;
        for (int i : it->second) {
          const glm::vec2 d = pole(i).ground - at;
          if (glm::dot(d, d) <= r2) f(i);
        }
      }
    }
  }
  const std::vector<int>& near(int i) const { return near_[static_cast<size_t>(i)]; }

  int pole_index(int id) const {
    const auto it = index_.find(id);
    return it == index_.end() ? -1 : it->second;
  }

  static int yaw_bin(float yaw, float bin) {
    const float w = wrap_pi(yaw);
    return static_cast<int>(std::floor((w + kPi) / bin + 1e-4f));
  }
  uint64_t key_of(int left, int right, float heading, float left_yaw, float right_yaw, int prev, int via) const {
    const uint64_t h = static_cast<uint64_t>(yaw_bin(heading, 1.0f * kDeg)) & 0x1ff;
    const uint64_t yl = static_cast<uint64_t>(yaw_bin(left_yaw - heading, 10.0f * kDeg)) & 0x3f;
    const uint64_t yr = static_cast<uint64_t>(yaw_bin(right_yaw - heading, 10.0f * kDeg)) & 0x3f;
    return (uint64_t(uint16_t(left)) << 48) | (uint64_t(uint16_t(right)) << 32) | (h << 23) | (yl << 17) |
           (yr << 11) | (uint64_t(class_[prev] & 0x7) << 8) | uint64_t(via & 0xff);
  }
  uint64_t key_of(const ChoreographyState& s, int via) const {
    return key_of(pole_index(s.pose.feet[0].pole), pole_index(s.pose.feet[1].pole), s.pose.yaw, s.pose.feet[0].yaw,
                  s.pose.feet[1].yaw, action_index(s.prev_action), via);
  }

  // Via poles passed after standing on (left, right) with `via` passed before.
  int advance_via(int left, int right, int via) const {
    while (via < static_cast<int>(rq_.via.size())) {
      const int v = pole_index(rq_.via[static_cast<size_t>(via)]);
      if (v != left && v != right) break;
      ++via;
    }
    return via;
  }

  // ---- the heuristic ----------------------------------------------------------------
  glm::vec2 goal_mid() const {
    return 0.5f * (pole(pole_index(rq_.to.left)).ground + pole(pole_index(rq_.to.right)).ground);
  }
  double relaxed_cost(double distance) const {
    if (distance <= 0.0) return 0.0;
    const double d_max = std::max(step_mid_, r_max_);
    const double k = std::ceil(distance / d_max - 1e-9);
    return c_min_ * k + std::max(0.0, distance - k * step_mid_) / rq_.max_v0;
  }
  Cost midpoint_heuristic(const glm::vec2& mid, int via) const {
    constexpr double half = 0.5 * kRouteStanceWidth + 0.1;  // a stance's midpoint to its poles
    double d = 0.0;
    glm::vec2 at = mid;
    double slack = half;
    for (size_t k = static_cast<size_t>(via); k < rq_.via.size(); ++k) {
      const glm::vec2 v = pole(pole_index(rq_.via[k])).ground;
      d += std::max(0.0, double(glm::length(v - at)) - slack);
      at = v;
      slack = 2.0 * half;
    }
    d += std::max(0.0, double(glm::length(goal_mid() - at)) - (slack - half) - 0.1);
    return {rq_.prefer == RoutePrefer::time ? relaxed_cost(d) : 0.0, relaxed_cost(d)};
  }
  // The heuristic of the state on poles (left, right) with `via` via poles passed and its
  // stance midpoint at `mid`: the larger of the midpoint bound and the stance-graph bound.
  // A state the stance graph cannot bring to the goal at all is queued behind every other
  // (kUnreachable added): it is expanded only when no route exists, to find the gap.
  Cost heuristic(const Move& m, const glm::vec2& mid, int via) const {
    const Cost h = midpoint_heuristic(mid, via);
    if (relax_h_.empty()) return h;
    const int p = relax_node(m.left, m.right, m.jump);
    if (p < 0) return h;
    const Cost ph = relax_h_[static_cast<size_t>(via)][static_cast<size_t>(p)];
    if (!std::isfinite(ph.primary)) return Cost{h.primary + kUnreachable, h.time + kUnreachable};
    return h < ph ? ph : h;
  }
  Cost move_cost_of(bool jump, double duration) const {
    const double primary = rq_.prefer == RoutePrefer::time    ? duration
                           : rq_.prefer == RoutePrefer::steps ? (jump ? 0.0 : 1.0)
                                                              : (jump ? 1.0 : 0.0);
    return {primary, duration};
  }
  Cost move_cost(const Move& m) const { return move_cost_of(m.jump, m.duration); }

  // ---- the stance graph ---------------------------------------------------------------
  // A relaxation of the search, computed before it: a node for every ordered pair of
  // poles (left, right) a stance can stand on (one pole, or two at most the stance width
  // apart), twice for two poles at least 0.2 m apart: "landed", the stance a jump lands
  // in (feet on the pole centres, the heading the poles give), and "free", any other
  // stance on them (any heading, the soles anywhere on the discs). The edges: a step
  // moves one foot (the other one stays in its place) into a free node, at the least
  // cost of any step; a jump lands in a landed node (a free one on one pole) where the
  // projectile can cross, at the fixed jump time plus the least flight at max_v0 over the
  // distance less the soles' play, from the highest take-off pelvis to the exact landing
  // pelvis; from a landed node only with the search's own turn (120°) and direction
  // (100°) limits (1° play). Every move of the search maps onto an edge no dearer than
  // it, so the distances to the goal (a Dijkstra from it, one round a via pole, each from
  // the nodes on its pole at the next round's distances) are a consistent lower bound of
  // the cost to go.
  static constexpr double kUnreachable = 1e6;
  struct RelaxNode {
    int l = -1, r = -1;       // pole indices
    bool landed = false;      // landed by a jump: heading and feet known
    bool landable = false;    // a jump can land in this node
    glm::vec2 mid{0.0f};      // the midpoint of the poles' axes
    float heading = 0.0f;     // landed: the heading the poles give
    glm::vec2 fwd{0.0f};      // landed: its forward direction (x, z)
    double slack = 0.0;       // how far the take-off pelvis may stand from `mid`
    double take_off_max = 0;  // the take-off pelvis stands at most this high
    double landing_min = 0;   // landable: the landing pelvis at least this high
  };
  // The shortest flight at launch speeds up to v0 over at least `distance` and a rise of
  // at least `rise` (NaN when none reaches): a projectile flying t seconds needs
  // v^2 t^2 = d^2 + (rise' + g t^2 / 2)^2, least at the rise' nearest -g t^2 / 2.
  static double least_flight(double distance, double rise, double v0, double g) {
    const double t0 = distance / v0;
    if (-0.5 * g * t0 * t0 >= rise) return t0;
    const double b = v0 * v0 - g * rise, disc = b * b - g * g * (distance * distance + rise * rise);
    if (disc < 0.0 || b < 0.0) return NAN;
    return std::sqrt(2.0 * (b - std::sqrt(disc)) / (g * g));
  }
  std::vector<RelaxNode> relax_;
  std::vector<std::vector<int>> relax_by_left_, relax_by_right_;  // pole -> nodes with that left / right pole
  std::vector<std::vector<Cost>> relax_h_;                        // [via passed][node]; empty: not used
  size_t relaxations_ = 0;
  bool relax_built_ = false;

  // The search's successor of a move onto (left, right): landed when a jump onto two poles.
  int relax_node(int left, int right, bool jump) const {
    if (left < 0 || right < 0 || relax_by_left_.empty()) return -1;
    const bool landed = jump && left != right && glm::length(pole(left).ground - pole(right).ground) >= 0.2f;
    for (int k : relax_by_left_[static_cast<size_t>(left)]) {
      const RelaxNode& n = relax_[static_cast<size_t>(k)];
      if (n.r == right && n.landed == landed) return k;
    }
    return -1;
  }

  // The relaxation (see above): its nodes, a grid of cells for the jump neighbours, and a
  // Dijkstra from the goal for each round (one per via pole, the last to the goal).
  void build_relaxation();

  // A node for every stance the search can stand on (one pole, or two near ones; twice for
  // two poles: free and landed).
  void add_relax_nodes();

  // The farthest a jump's stance midpoint travels, and the nodes by their midpoints in cells
  // of that size: a node's jump neighbours are in the 3x3 cells around its own.
  double relax_jump_reach() const { return r_max_ + 2.0 * (double(radius_max_) + double(spacing_)) + 2e-3; }
  struct RelaxCells {
    double cell = 0.5;
    std::unordered_map<int64_t, std::vector<int>> map;
    double checks = 0.0;  // neighbour checks one round makes (too many: no bound from here)
    std::pair<int, int> of(const glm::vec2& p) const {
      return {static_cast<int>(std::floor(p.x / cell)), static_cast<int>(std::floor(p.y / cell))};
    }
  };
  RelaxCells relax_cells() const;

  // One round of the relaxation: the cost to go from every node, from the nodes on this
  // round's via pole (at the next round's costs) or, in the last round, from the goal.
  void relax_round(size_t round, size_t rounds, const RelaxCells& cells);

  // The jumps into node `k` from the nodes around it: `relax(j, edge)` for each take-off
  // node j not yet done that the projectile can cross from.
  template <class Relax>
  void relax_jumps_into(int k, const RelaxCells& cells, const std::vector<char>& done, Relax&& relax) const {
    const double jump_reach = relax_jump_reach();
    const double v0_bound = rq_.max_v0 + 1e-5;  // arcs round V0 to whole cm/s
    const float turn_max = 121.0f * kDeg;
    const double back_cos = std::cos(101.0 * double(kDeg));
    const RelaxNode& y = relax_[static_cast<size_t>(k)];  // the node moved into
    const auto [cx, cz] = cells.of(y.mid);
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = cells.map.find(cell_key(cx + dx, cz + dz));
        if (it == cells.map.end()) continue;
        for (int j : it->second) {
          if (done[static_cast<size_t>(j)]) continue;
          const RelaxNode& x = relax_[static_cast<size_t>(j)];  // the take-off
          if (x.l == y.l && x.r == y.r) continue;                // no hop onto the same poles
          const glm::vec2 travel = y.mid - x.mid;
          const double d = glm::length(travel);
          if (d > jump_reach) continue;
          if (x.landed) {
            if (y.landed && std::fabs(wrap_pi(y.heading - x.heading)) > turn_max) continue;
            if (d > 0.3 + 0.01 && double(glm::dot(travel, x.fwd)) < back_cos * d) continue;
          }
          const double flight = least_flight(std::max(0.0, d - x.slack - y.slack), y.landing_min - x.take_off_max,
                                             v0_bound, stage_.g);
          if (!std::isnan(flight)) relax(j, move_cost_of(true, jump_fixed_ + flight));
        }
      }
    }
  }

  // ---- moves ------------------------------------------------------------------------
  std::optional<glm::vec3> pelvis_over(const std::array<FootState, 2>& feet, float yaw, float ext) const {
    return pelvis_over_feet(sk_, feet, yaw, ext);
  }

  // The arc of a jump: variant 0 the fastest that lands, 1 halfway to the least V0.
  struct Arc {
    float v0;
    bool high;
    double flight;
  };
  std::optional<Arc> arc(double distance, double rise, int variant) const {
    const double g = stage_.g, least = least_launch_speed(distance, rise, g);
    if (least > rq_.max_v0 + 1e-9) return std::nullopt;
    auto try_v = [&](double v, std::optional<Arc>& best) {
      const float vf = static_cast<float>(std::round(v * 100.0) / 100.0);
      if (vf > rq_.max_v0 + 1e-6 || !(vf > 0.0f)) return;
      JumpSolution sol;
      if (!JumpJob{distance, rise, double(vf), g, &sol}.run()) return;
      for (bool high : {false, true}) {
        const JumpArc& a = high ? sol.high : sol.low;
        if (rise > 0.0 && a.apex_time >= a.flight_time) continue;  // still rising at contact
        if (!best || a.flight_time < best->flight - 1e-12) best = Arc{vf, high, a.flight_time};
      }
    };
    std::optional<Arc> fastest;
    double top = rq_.max_v0;
    if (rise > 0.0 && distance > 1e-6) {
      // The low arc stops rising at contact at the speed whose apex is the landing point.
      const double vy = std::sqrt(2.0 * g * rise), t = vy / g, vx = distance / t;
      top = std::min(top, std::sqrt(vx * vx + vy * vy));
    }
    const double floor_v = std::floor(top * 100.0 + 1e-6) / 100.0;
    for (double v : {floor_v, floor_v - 0.01, floor_v - 0.02, std::ceil(least * 100.0 - 1e-6) / 100.0,
                     std::ceil(least * 100.0 - 1e-6) / 100.0 + 0.01}) {
      if (v >= least - 1e-9) try_v(v, fastest);
    }
    if (!fastest || variant == 0) return fastest;
    std::optional<Arc> half;
    try_v(0.5 * (least + double(fastest->v0)) + 0.005, half);
    if (!half || half->v0 == fastest->v0) return std::nullopt;
    return half;
  }

  // A jump from `pose` onto (la, rb): the landing heading and the pelvis at take-off and
  // at landing contact, as the choreographer computes them.
  struct Landing {
    float heading = 0.0f;
    glm::vec3 p0{0.0f}, p1{0.0f};
  };
  // `take_off`: the take-off pelvis when the caller has it; `cache`: see LandingCache.
  float pole_pair_heading(int la, int rb) const {
    return yaw_of(glm::vec3(-(pole(la).ground.y - pole(rb).ground.y), 0.0f, pole(la).ground.x - pole(rb).ground.x));
  }
  std::optional<Landing> landing(const PoseState& pose, int la, int rb, const std::optional<glm::vec3>* take_off = nullptr,
                                 LandingCache* cache = nullptr) const {
    Landing out;
    float heading = pose.yaw;
    bool two_poles = false;
    if (cache && la != rb) {
      two_poles = cache->two_poles;
      if (two_poles) heading = cache->raw;
    } else {
      two_poles = la != rb && glm::length(pole(la).ground - pole(rb).ground) >= 0.2f;
      if (two_poles) heading = pole_pair_heading(la, rb);
    }
    out.heading = pose.yaw + wrap_pi(heading - pose.yaw);
    const auto p0 = take_off ? *take_off : pelvis_over(pose.feet, pose.yaw, takeoff_ext_);
    if (!p0) return std::nullopt;
    std::optional<glm::vec3> p1;
    const bool rigid = la == rb;
    if (cache && cache->valid && (rigid || (two_poles && std::fabs(wrap_pi(cache->heading - out.heading)) < 1e-3f))) {
      if (cache->ok) p1 = cache->p1;
    } else {
      std::array<FootState, 2> land;
      land[0] = {pole(la).top(), out.heading, pole(la).id};
      land[1] = {pole(rb).top(), out.heading, pole(rb).id};
      if (la == rb) {
        const glm::vec3 off = rotate_yaw(out.heading, {spacing_ * 0.5f, 0.0f, 0.0f});
        land[0].sole += off;
        land[1].sole -= off;
      }
      p1 = pelvis_over(land, out.heading, landing_ext_);
      if (cache && (two_poles || rigid)) {
        cache->valid = true;
        cache->ok = p1.has_value();
        cache->heading = out.heading;
        cache->p1 = p1.value_or(glm::vec3(0.0f));
      }
    }
    if (!p1) return std::nullopt;
    out.p0 = *p0;
    out.p1 = *p1;
    return out;
  }
  // The move of variant `variant` onto (la, rb) with its arc, or nullopt.
  std::optional<Move> jump_move(const PoseState& pose, int la, int rb, int variant) const {
    const auto l = landing(pose, la, rb);
    if (!l) return std::nullopt;
    const double distance = glm::length(xz(l->p1) - xz(l->p0));
    const auto a = arc(distance, double(l->p1.y) - double(l->p0.y), variant);
    if (!a) return std::nullopt;
    Move m;
    m.jump = true;
    m.variant = static_cast<uint8_t>(variant);
    m.left = la;
    m.right = rb;
    m.v0 = a->v0;
    m.high_arc = a->high;
    m.distance = distance;
    m.duration = jump_fixed_ + a->flight;
    return m;
  }

  // Every move from `s` passing the cheap checks: f(move, predicted key, stance midpoint after).
  template <class F>
  void enumerate(const ChoreographyState& s, int via, F&& f) {
    const PoseState& pose = s.pose;
    const int prev = action_index(s.prev_action);
    const int cur[2] = {pole_index(pose.feet[0].pole), pole_index(pose.feet[1].pole)};
    if (cur[0] < 0 || cur[1] < 0) return;
    const glm::vec3 left_dir = rotate_yaw(pose.yaw, {1.0f, 0.0f, 0.0f});
    const glm::vec3 fwd_dir = rotate_yaw(pose.yaw, {0.0f, 0.0f, 1.0f});
    // Steps.
    for (Side free : {Side::left, Side::right}) {
      const Side sup = free == Side::left ? Side::right : Side::left;
      const size_t fi = static_cast<size_t>(free), si = static_cast<size_t>(sup);
      const int s_pole = cur[si];
      const FootState& sup_foot = pose.feet[si];
      const FootState& free_foot = pose.feet[fi];
      const std::vector<int>& near_support = near(s_pole);
      for (size_t t = 0; t <= near_support.size(); ++t) {
        const int v = t < near_support.size() ? near_support[t] : s_pole;
        if (v == cur[fi]) continue;
        const glm::vec3 goal = sole_on_pole(pole(v), free, sup_foot, pose.yaw, spacing_);
        const glm::vec3 ls = free == Side::left ? goal : sup_foot.sole, rs = free == Side::left ? sup_foot.sole : goal;
        float heading = pose.yaw;
        const glm::vec2 d = xz(ls) - xz(rs);
        if (glm::length(d) >= 0.2f) heading = yaw_of(glm::vec3(-d.y, 0.0f, d.x));
        heading = pose.yaw + wrap_pi(heading - pose.yaw);
        const float turn = std::fabs(heading - pose.yaw);
        const float side = glm::dot(goal - sup_foot.sole, left_dir) * (free == Side::left ? 1.0f : -1.0f);
        if (side < 0.02f) continue;  // the feet would cross
        const float fwd = glm::dot(goal - free_foot.sole, fwd_dir);
        const float lat = std::fabs(glm::dot(goal - free_foot.sole, left_dir));
        std::optional<bool> standable[2];  // by pivot
        for (int kind = 1; kind <= 5; ++kind) {
          bool ok = false;
          switch (kind) {
            case 1: ok = fwd > 0.05f && turn <= 45.0f * kDeg; break;               // AS2
            case 2: ok = fwd < -0.05f && turn <= 45.0f * kDeg; break;              // AS3
            case 3: ok = turn <= 90.0f * kDeg; break;                              // AS4
            case 4: ok = turn <= 20.0f * kDeg && lat >= std::fabs(fwd); break;    // AS5
            case 5: ok = turn >= 20.0f * kDeg && turn <= 150.0f * kDeg; break;    // AS6
          }
          if (!ok || step_cost_[prev][kind] <= 0.0) continue;
          const bool pivot = pivot_[prev][kind];
          auto& st = standable[pivot ? 1 : 0];
          if (!st) {
            // The action ends with the pelvis over the feet's middle (PT1, shift 0).
            FootState sf = sup_foot, ff{goal, heading, pole(v).id};
            if (pivot) sf.yaw = heading;
            const glm::vec2 at = (xz(sf.sole) + xz(ff.sole)) * 0.5f;
            st = pelvis_height_for(sk_, at, heading, sup, sf, stand_ext_).has_value() &&
                 pelvis_height_for(sk_, at, heading, free, ff, free_ext_).has_value();
          }
          if (!*st) continue;
          Move m;
          m.kind = static_cast<uint8_t>(kind);
          m.left = free == Side::left ? v : cur[0];
          m.right = free == Side::left ? cur[1] : v;
          m.duration = step_cost_[prev][kind];
          const float sup_yaw = pivot ? heading : sup_foot.yaw;
          const float yl = free == Side::left ? heading : sup_yaw, yr = free == Side::left ? sup_yaw : heading;
          f(m, key_of(m.left, m.right, heading, yl, yr, kind, advance_via(m.left, m.right, via)), xz(ls + rs) * 0.5f);
        }
      }
    }
    // Jumps.
    const auto p0 = pelvis_over(pose.feet, pose.yaw, takeoff_ext_);
    if (!p0) return;
    const double g = stage_.g, v0 = rq_.max_v0;
    const double dh_lb = double(hmin_) + std::max(0.0, lift_min_) - double(p0->y);
    const double reach = v0 / g * std::sqrt(std::max(0.0, v0 * v0 - 2.0 * g * dh_lb)) + 0.5 * kRouteStanceWidth + 0.1;
    for_poles_within(xz(*p0), reach, [&](int a) {
      auto land_on = [&](int la, int rb, LandingCache* cache) {
        const auto l = landing(pose, la, rb, &p0, cache);
        if (!l || std::fabs(l->heading - pose.yaw) > 120.0f * kDeg) return;
        const glm::vec2 travel = xz(l->p1) - xz(l->p0);
        const double distance = glm::length(travel);
        if (distance > 0.3 && glm::dot(travel, xz(fwd_dir)) < std::cos(100.0f * kDeg) * distance) return;
        const double rise = double(l->p1.y) - double(l->p0.y);
        if (least_launch_speed(distance, rise, g) > rq_.max_v0 + 1e-9) return;
        Move m;
        m.jump = true;
        m.left = la;
        m.right = rb;
        m.distance = distance;
        if (exact_arcs_) {
          const auto a0 = arc(distance, rise, 0);
          if (!a0) return;
          m.v0 = a0->v0;
          m.high_arc = a0->high;
          m.duration = jump_fixed_ + a0->flight;
        } else {
          // The arc is chosen when the move is popped; until then a lower bound of its
          // time (no flight is shorter than R at V0).
          m.variant = kArcPending;
          m.duration = jump_fixed_ + distance / rq_.max_v0;
        }
        f(m, key_of(la, rb, l->heading, l->heading, l->heading, 6, advance_via(la, rb, via)), xz(l->p1));
      };
      if (a == cur[0] && a == cur[1]) {
        // no hop in place: it changes nothing
      } else {
        land_on(a, a, &one_pole_cache_[static_cast<size_t>(a)]);
      }
      const std::vector<int>& near_a = near(a);
      for (size_t k = 0; k < near_a.size(); ++k) {
        const int b = near_a[k];
        if (a == cur[0] && b == cur[1]) continue;
        land_on(a, b, &landing_cache_[near_base_[static_cast<size_t>(a)] + k]);
      }
    });
  }

  RoutineItem item_of(const Move& m) const {
    RoutineItem it;
    it.left_pole = pole(m.left).id;
    it.right_pole = pole(m.right).id;
    if (m.jump) {
      it.kind = RoutineItem::Kind::jump;
      it.name = m.distance <= 1.0 ? "standing" : "pole";
      it.jump.v0 = m.v0;
      it.jump.high_arc = m.high_arc;
    } else {
      it.kind = RoutineItem::Kind::action;
      it.name = action_id(m.kind);
    }
    return it;
  }

  // Generates the move in full from `s` (advancing it and `tail`); true when it
  // generates, passes the reach check over its interval and plants the feet as named.
  bool generate(const Move& m, int index, ChoreographyState& s, Timeline& tail, bool check_reach_now) {
    ++generated_;
    const RoutineItem it = item_of(m);
    const double t0 = s.body_t;
    if (generate_item(stage_, it, index, sk_, s, tail)) return false;
    if (check_reach_now) {
      scratch_.timeline = std::move(tail);
      const bool reach_ok = !check_reach(scratch_, sk_, 1.0 / std::max(stage_.fps, 1.0), t0, s.body_t);
      tail = std::move(scratch_.timeline);
      if (!reach_ok) return false;
    }
    if (s.pose.feet[0].pole != it.left_pole || s.pose.feet[1].pole != it.right_pole) return false;
    trim(tail);
    return true;
  }
  // The reach check of the moves on the way to `goal` (the search generates without it):
  // each failing move is forbidden from the state it leaves. True when all pass.
  bool check_plan_reach(int goal) {
    bool ok = true;
    for (int n = goal; n > 0; n = nodes_[static_cast<size_t>(n)].parent) {
      const Node& node = nodes_[static_cast<size_t>(n)];
      const Node& from = nodes_[static_cast<size_t>(node.parent)];
      ChoreographyState s = from.state;
      from.tail.load(work_);
      if (!generate(node.move, from.depth, s, work_, true)) {
        banned_.insert({from.key, signature(node.move)});
        ok = false;
      }
    }
    return ok;
  }
  // Keeps what generate_item reads of the keys so far: the last key of each track, without
  // the parameters that made it (the posers write those, never read them), so that the
  // states' tails copy without allocating more than their vectors.
  static void trim(Timeline& tl) {
    for (Track& t : tl.tracks) {
      if (t.keys.size() > 1) t.keys.erase(t.keys.begin(), t.keys.end() - 1);
      if (!t.keys.empty()) t.keys.back().params.clear();
    }
    tl.jumps.clear();
  }

  std::optional<Error> check_request(RouteResult& r) {
    auto bad = [&](const std::string& what) {
      r.bad_request = true;
      r.error = what;
      return what;
    };
    if (!(rq_.max_v0 > 0.0) || !std::isfinite(rq_.max_v0)) return bad("--max-v0 must be > 0 m/s");
    for (int id : {rq_.from.left, rq_.from.right}) {
      if (pole_index(id) < 0) return bad("from: no pole " + std::to_string(id) + " on the stage");
    }
    for (int id : {rq_.to.left, rq_.to.right}) {
      if (pole_index(id) < 0) return bad("to: no pole " + std::to_string(id) + " on the stage");
    }
    for (int id : rq_.via) {
      if (pole_index(id) < 0) return bad("via: no pole " + std::to_string(id) + " on the stage");
    }
    if (stage_.poles.size() > 65535) return bad("the planner handles at most 65535 poles");
    if (rq_.via.size() > 200) return bad("at most 200 via poles");
    return std::nullopt;
  }

  bool start(ChoreographyState* s, Timeline* tail, std::string* why) {
    Performance p;
    p.fps = stage_.fps;
    p.g = stage_.g;
    p.poles = stage_.poles;
    p.start_left_pole = rq_.from.left;
    p.start_right_pole = rq_.from.right;
    p.start_yaw = start_yaw_;
    const auto st = start_state(p, sk_, tail);
    if (!st) {
      *why = "cannot stand on the start stance (poles " + std::to_string(rq_.from.left) + " and " +
             std::to_string(rq_.from.right) + ")";
      return false;
    }
    *s = *st;
    trim(*tail);
    for (size_t i = 0; i < rq_.prefix.size(); ++i) {
      if (auto e = generate_item(stage_, rq_.prefix[i], static_cast<int>(i), sk_, *s, *tail)) {
        *why = "the routine before the route does not generate: " + e->message;
        return false;
      }
      trim(*tail);
    }
    return true;
  }

  void compute_start_yaw() {
    if (rq_.start_yaw) {
      start_yaw_ = *rq_.start_yaw;
    } else if (rq_.from.left == stage_.start_left_pole && rq_.from.right == stage_.start_right_pole) {
      start_yaw_ = stage_.start_yaw;
    } else {
      const glm::vec2 d = pole(pole_index(rq_.from.left)).ground - pole(pole_index(rq_.from.right)).ground;
      start_yaw_ = glm::length(d) >= 0.2f ? yaw_of(glm::vec3(-d.y, 0.0f, d.x)) : stage_.start_yaw;
    }
  }

  RouteGap find_gap(const std::unordered_set<int>& reached, int target) const {
    RouteGap best;
    best.least_v0 = INFINITY;
    best.longest_step = longest_step_;
    const glm::vec2 goal = pole(target).ground;
    for (int a : reached) {
      const float da = glm::length(pole(a).ground - goal);
      for (size_t b = 0; b < stage_.poles.size(); ++b) {
        if (reached.count(static_cast<int>(b))) continue;
        const Pole& pb = stage_.poles[b];
        if (glm::length(pb.ground - goal) >= da - 1e-4f) continue;  // not towards the goal
        const double distance = glm::length(pb.ground - pole(a).ground);
        const double rise = double(pb.height) - double(pole(a).height);
        const double v = least_launch_speed(distance, rise, stage_.g);
        if (v < best.least_v0) {
          best.least_v0 = v;
          best.from_pole = pole(a).id;
          best.to_pole = pb.id;
          best.distance = distance;
          best.rise = rise;
        }
      }
    }
    return best;
  }

  std::vector<Node> nodes_;
  Timeline work_;  // the keys a move is generated onto (its vectors keep their capacity)
  struct StepTaken {
    double length;  // support pole to the new pole, m
    int parent;     // the node it leaves
    Move move;
  };
  std::vector<StepTaken> steps_;  // the steps generated in this run
  // Moves the full sampling of a plan found short (by the key of the state they leave
  // and their signature); the state keys and signatures of the last plan's moves.
  std::set<std::pair<uint64_t, uint64_t>> banned_;
  std::vector<uint64_t> plan_parents_, plan_signatures_;

 public:
  static uint64_t signature(const Move& m) {
    return (uint64_t(m.jump) << 56) | (uint64_t(m.kind) << 48) | (uint64_t(m.variant) << 40) |
           (uint64_t(uint16_t(m.left)) << 16) | uint64_t(uint16_t(m.right));
  }
  // Forbids the plan's move `index` from the state it left, for the next run().
  void ban(size_t index) { banned_.insert({plan_parents_.at(index), plan_signatures_.at(index)}); }
  size_t banned() const { return banned_.size(); }
  // The last run() found a plan with a move that fails the reach check: it is banned now.
  bool retry() const { return retry_; }
  // States expanded by the runs after the first: they count against max_expansions (the
  // first run is a quick try on its own budget).
  void explain_no_route(RouteResult& r, const std::unordered_set<int>& reached, size_t budget);
  void collect_plan(int goal_node, RouteResult& r);
  void explain_gave_up(RouteResult& r, bool out_of_memory) const;
  void reset_search();
  void spend(size_t expanded) { spent_ = expanded; }

 private:
  bool retry_ = false;
  bool eager_reach_ = false;  // the reach check on every generated move (after a plan failed it)
  size_t spent_ = 0;
};

}  // namespace meihua::route_detail
