#include "core/route/route.h"

#include "core/choreography/action_graph.h"
#include "core/choreography/choreography.h"
#include "core/choreography/jump.h"
#include "core/choreography/posers.h"
#include "core/anim/sampler.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <queue>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace meihua {
namespace {

constexpr float kDeg = kPi / 180.0f;
constexpr int kActionCount = 7;  // AS1..AS7: index 0..6
constexpr double kTie = 1e-9;


// x less the nearest whole number of turns: in [-pi, pi] (std::remainder without the
// library call, which the planner makes for every candidate move).
float wrap_pi(float x) {
  constexpr float turn = 2.0f * kPi;
  const float k = x / turn;
  return x - turn * static_cast<float>(static_cast<long>(k + (k >= 0.0f ? 0.5f : -0.5f)));
}

std::string action_id(int index) { return "AS" + std::to_string(index + 1); }
int action_index(std::string_view id) {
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
StepTables step_tables() {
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
  void build_relaxation() {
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
  void add_relax_nodes() {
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
  RelaxCells relax_cells() const {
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
  void relax_round(size_t round, size_t rounds, const RelaxCells& cells) {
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

// route_performance that also gives the generator's states (one per item and the end).
std::optional<Error> route_performance_states(const RouteRequest& request, const RouteResult& result,
                                                    Performance* out, std::vector<ChoreographyState>* states);

// The first planned move (index among the moves after `prefix` items) during which a
// frame of `perf`, sampled with the joint-limited IK, leaves a limb more than 1 mm short.
// `states`: the generator's states of perf's routine (generate_timeline).
std::optional<size_t> first_short_move(const Performance& perf, const std::vector<ChoreographyState>& states,
                                       size_t prefix) {
  const Skeleton sk;
  if (states.size() <= prefix + 1) return std::nullopt;
  const double start = states[prefix].body_t;
  const int frames = frame_count(perf.timeline.duration(), perf.fps);
  for (int f = 0; f < frames; ++f) {
    const double t = f / perf.fps;
    if (t < start - 1e-9) continue;
    PoseSample sample;
    if (!(SamplePoseJob{&perf, &sk, t, true, &sample}).run()) continue;
    bool short_limb = false;
    for (const IkResult& ik : sample.ik) short_limb = short_limb || ik.shortfall >= 1e-3f;
    if (!short_limb) continue;
    size_t item = prefix;
    while (item + 2 < states.size() && t >= states[item + 1].body_t - 1e-9) ++item;
    return item - prefix;
  }
  return std::nullopt;
}

}  // namespace

namespace {

// One search from `request.from` (after its prefix) through its via poles to its goal.
RouteResult plan_search(const RouteRequest& request) {
  // The search checks each move's keys for reach (check_reach); the whole plan is then
  // regenerated and sampled frame by frame with the joint-limited IK. A move that falls
  // short there is forbidden from the state it left and the search runs again.
  constexpr int kAttempts = 200;
  Planner p(request);
  size_t expanded = 0, again_expanded = 0, generated = 0;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    p.spend(again_expanded);
    RouteResult r = p.run();
    expanded += r.expanded;
    if (attempt > 0) again_expanded += r.expanded;
    r.expanded = expanded;
    generated = std::max(generated, r.generated);  // the planner counts across runs
    r.generated = generated;
    if (p.retry()) continue;
    if (!r.feasible) {
      if (p.banned() > 0) {
        r.error = message_of(r.error) + "; " + std::to_string(p.banned()) +
                   " planned moves were left out: a leg or arm falls short in them (at a key or a sampled frame)";
      }
      return r;
    }
    Performance perf;
    std::vector<ChoreographyState> states;
    if (auto err = route_performance_states(request, r, &perf, &states)) {
      r.feasible = false;
      r.error = "internal: the planned route does not generate: " + err->message;
      return r;
    }
    const auto short_move = first_short_move(perf, states, request.prefix.size());
    if (!short_move) return r;
    p.ban(*short_move);
  }
  RouteResult r;
  r.expanded = expanded;
  r.generated = generated;
  r.error = "no route found whose every move the legs and arms reach (" + std::to_string(p.banned()) +
            " planned moves fell short, at key or sampled frame)";
  return r;
}

double cost_of_moves(const std::vector<RouteMove>& moves, RoutePrefer prefer) {
  double c = 0.0;
  for (const RouteMove& m : moves) {
    const bool jump = m.item.kind == RoutineItem::Kind::jump;
    c += prefer == RoutePrefer::time ? m.duration : prefer == RoutePrefer::steps ? (jump ? 0.0 : 1.0) : (jump ? 1.0 : 0.0);
  }
  return c;
}

// The legs between via poles, one search each (route.h).
RouteResult plan_legs(const RouteRequest& request) {
  RouteResult total;
  RouteRequest leg = request;
  for (size_t i = 0; i <= request.via.size(); ++i) {
    const bool last = i == request.via.size();
    leg.via = last ? std::vector<int>{} : std::vector<int>{request.via[i]};
    RouteResult r = plan_search(leg);
    total.expanded += r.expanded;
    total.generated += r.generated;
    if (!r.feasible) {
      r.expanded = total.expanded;
      r.generated = total.generated;
      if (!r.bad_request && !last) {
        r.error = "leg " + std::to_string(i + 1) + " (to via pole " + std::to_string(request.via[i]) +
                  "): " + message_of(r.error);
      }
      return r;
    }
    // Cut at the first move onto the via pole (none: the leg starts on it).
    size_t keep = r.moves.size();
    if (!last) {
      keep = 0;
      for (size_t k = 0; k < r.moves.size(); ++k) {
        if (r.moves[k].item.left_pole == request.via[i] || r.moves[k].item.right_pole == request.via[i]) {
          keep = k + 1;
          break;
        }
      }
    }
    for (size_t k = 0; k < keep; ++k) {
      total.moves.push_back(r.moves[k]);
      total.duration += r.moves[k].duration;
      leg.prefix.push_back(r.moves[k].item);
    }
  }
  total.cost = cost_of_moves(total.moves, request.prefer);
  // Each leg's plan was sampled with the IK as a whole; the joined plan is once more.
  Performance perf;
  std::vector<ChoreographyState> states;
  if (auto err = route_performance_states(request, total, &perf, &states)) {
    total.error = "internal: the planned route does not generate: " + err->message;
    return total;
  }
  if (const auto short_move = first_short_move(perf, states, request.prefix.size())) {
    total.error = "the via legs' route has a move a leg or arm falls short in (move " + std::to_string(*short_move + 1) + ")";
    return total;
  }
  total.feasible = true;
  return total;
}

}  // namespace

RouteResult plan_route(const RouteRequest& request) {
  if (!request.stage) {
    RouteResult r;
    r.bad_request = true;
    r.error = "no stage";
    return r;
  }
  const auto t0 = std::chrono::steady_clock::now();
  RouteResult r = request.via.empty() ? plan_search(request) : plan_legs(request);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (r.gave_up && r.error) {
    std::string& m = r.error->message;
    if (const size_t at = m.find(kSecondsMark); at != std::string::npos) {
      m.replace(at, std::string_view(kSecondsMark).size(), fmt::format("{:.1f} s", r.seconds));
    }
  }
  return r;
}

std::optional<Error> route_performance(const RouteRequest& request, const RouteResult& result,
                                             Performance* out) {
  return route_performance_states(request, result, out, nullptr);
}

namespace {
std::optional<Error> route_performance_states(const RouteRequest& request, const RouteResult& result,
                                                    Performance* out, std::vector<ChoreographyState>* states) {
  Performance p;
  p.name = request.stage->name;
  p.fps = request.stage->fps;
  p.g = request.stage->g;
  p.poles = request.stage->poles;
  p.start_left_pole = request.from.left;
  p.start_right_pole = request.from.right;
  if (request.start_yaw) {
    p.start_yaw = *request.start_yaw;
  } else if (request.from.left == request.stage->start_left_pole && request.from.right == request.stage->start_right_pole) {
    p.start_yaw = request.stage->start_yaw;
  } else {
    const Pole* l = request.stage->find_pole(request.from.left);
    const Pole* r = request.stage->find_pole(request.from.right);
    if (!l || !r) return "unknown start pole";
    const glm::vec2 d = l->ground - r->ground;
    p.start_yaw = glm::length(d) >= 0.2f ? yaw_of(glm::vec3(-d.y, 0.0f, d.x)) : request.stage->start_yaw;
  }
  p.tempo = request.stage->tempo;  // the prefix's lengths in beats, and its exaggeration
  p.exaggerate = request.stage->exaggerate;
  p.routine = request.prefix;
  for (const RouteMove& m : result.moves) p.routine.push_back(m.item);
  std::vector<ChoreographyState> own;
  if (auto err = generate_timeline(p, Skeleton(), states ? states : &own)) return err->message;
  *out = std::move(p);
  return std::nullopt;
}
}  // namespace

RouteStance far_corner_stance(const Performance& stage) {
  const Pole* a = stage.find_pole(stage.start_left_pole);
  const Pole* b = stage.find_pole(stage.start_right_pole);
  if (!a || !b || stage.poles.size() < 2) return {};
  const glm::vec2 mid = 0.5f * (a->ground + b->ground);
  const Pole* far = &stage.poles[0];
  for (const Pole& p : stage.poles) {
    if (glm::length(p.ground - mid) > glm::length(far->ground - mid)) far = &p;
  }
  const Pole* partner = nullptr;
  for (const Pole& p : stage.poles) {
    if (&p == far) continue;
    if (!partner || glm::length(p.ground - far->ground) < glm::length(partner->ground - far->ground)) partner = &p;
  }
  if (!partner) return {far->id, far->id};
  return far->ground.x >= partner->ground.x ? RouteStance{far->id, partner->id} : RouteStance{partner->id, far->id};
}

std::vector<RouteCandidate> route_candidates(const RouteRequest& request, const std::vector<RoutineItem>& routine) {
  Planner p(request);
  return p.candidates(routine);
}

RouteStance routine_end_stance(const Performance& performance) {
  Performance p = performance;
  std::vector<ChoreographyState> states;
  if (generate_timeline(p, Skeleton(), &states) || states.empty()) return {};
  return {states.back().pose.feet[0].pole, states.back().pose.feet[1].pole};
}

RouteResult plan_route_after_routine(const Performance& performance, RouteStance to, const RouteRequest& options) {
  RouteRequest rq = options;
  rq.stage = &performance;
  rq.from = {performance.start_left_pole, performance.start_right_pole};
  rq.start_yaw = performance.start_yaw;
  rq.prefix = performance.routine;
  rq.to = to;
  return plan_route(rq);
}

std::vector<glm::vec3> route_path(const Performance& stage, RouteStance from, const RouteResult& result) {
  std::vector<glm::vec3> out;
  auto add = [&](int left, int right) {
    const Pole* l = stage.find_pole(left);
    const Pole* r = stage.find_pole(right);
    if (l && r) out.push_back(0.5f * (l->top() + r->top()));
  };
  add(from.left, from.right);
  for (const RouteMove& m : result.moves) add(m.item.left_pole, m.item.right_pole);
  return out;
}

}  // namespace meihua
