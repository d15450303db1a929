// meihua core: the route planner. From a stance (the poles under the left and the right
// foot; one pole for both is allowed) to a goal stance, optionally through other poles
// in order, the sequence of stance actions and jumps that gets there at the least cost.
//
// A move is a stance action that moves one foot (AS2 step forward, AS3 step back, AS4
// triangle step, AS5 side step, AS6 turn) or a jump ("standing" for a hop of at most
// 1 m, "pole" for a longer one). A move is feasible when the choreographer generates it
// from the state the route has reached (core/choreography/choreography.h: the legs reach every key
// with the posers' own crouch, check_reach passes over its keys and frames), the
// sampler's joint-limited IK leaves no limb more than 1 mm short at any of its frames in
// the plan, and it keeps the route's rules:
//   - the feet never cross: a step puts the free foot on its own side of the support
//     foot (left of it for the left foot, in the heading before the step);
//   - the kinds: AS2 moves the free foot forward (more than 5 cm) and turns at most 45°,
//     AS3 moves it back and turns at most 45°, AS5 moves it more sideways than forward
//     and turns at most 20°, AS4 turns at most 90°, AS6 turns 20°-150°;
//   - a jump lands on one pole or on two poles at most kRouteStanceWidth apart, turns at
//     most 120°, does not fly backwards (more than 100° from the heading, for hops longer
//     than 0.3 m), with V0 <= max_v0: the fastest arc that lands (the low arc at the
//     largest V0 that is not still rising at contact, V0 in whole cm/s), or, when that
//     one cannot be generated, an arc halfway to the least V0.
// Cost (`prefer`): time, the moves' durations from the posers' defaults (a step is the
// sum of its posers' default times, a jump 1.77 s plus its flight); steps, the number of
// stance actions; jumps, the number of jumps (both with the time breaking ties).
//
// Via poles: the legs are planned one after another. Leg i searches from where the
// legs before it end, with via pole i as its only via and the goal as its goal; its plan
// is cut at the first move that stands on the via pole, and the next leg starts there
// (the moves so far as its prefix). The last leg plans to the goal. Each leg's search is
// small; the whole is the shortest route per leg, not over all the legs together.
//
// Bounds: a search stops after max_expansions states or when its states and queue
// would take more than max_search_bytes; it then says it gave up, after how many states
// and how long, never that the goal cannot be reached.
//
// Search: A* over states (left pole, right pole, heading, the feet's yaws relative to
// it in 10° bins, the previous action's class, the via poles passed). The heuristic is
// the larger of two lower bounds of the cost to go, both consistent, so the plan is
// optimal for the cost among the moves above:
//   - the midpoint bound: the stance's midpoint (which a jump carries exactly its
//     distance R and a step at most kRouteStanceWidth) needs k >= ceil(d / D) moves of
//     at least the cheapest move's time each plus the distance beyond k steps' worth at
//     V0 (D: the longest move the stage allows);
//   - the stance-graph bound: the distance to the goal in a graph with a node per
//     ordered pair of poles a stance can stand on (one pole, or two at most the stance
//     width apart; on two poles once as landed by a jump, with the heading the poles
//     give, and once as any other stance), step edges (the cheapest step's time) that
//     move one foot, and jump edges where the projectile can cross (the least flight at
//     V0 from the highest take-off pelvis to the exact landing pelvis, the distance less
//     the soles' play on the discs; from a landed stance only within the turn and
//     direction limits above), found with a Dijkstra from the goal before the search
//     (one round per via pole).
// Moves are enumerated with cheap geometric checks first (reach of the stance, the
// jump's least V0 from the exact take-off and landing points) and generated in full
// only when popped from the open list (lazily, each state-move pair at most once). The
// reach check runs on the moves of a plan found, and the whole plan is then generated
// and sampled frame by frame with the joint-limited IK: a move that fails either is
// forbidden from the state it leaves and the search runs again, so every plan returned
// passes both, and it is optimal among the moves that do.
#pragma once

#include "core/error.h"
#include "core/performance.h"
#include "core/anim/rig.h"

#include <optional>
#include <string>
#include <vector>

namespace meihua {

constexpr float kRouteStanceWidth = 1.0f;  // metres: the widest stance a route uses (pole axes)

struct RouteStance {
  int left = -1, right = -1;  // pole ids
  bool operator==(const RouteStance&) const = default;
};

enum class RoutePrefer { time, steps, jumps };

struct RouteRequest {
  const Performance* stage = nullptr;  // required: poles, fps, g (the routine is ignored)
  RouteStance from, to;
  std::vector<int> via;                // poles a foot must stand on, in this order
  double max_v0 = 5.0;                 // m/s, the fastest launch a jump may use
  RoutePrefer prefer = RoutePrefer::time;
  std::optional<float> start_yaw;      // heading at `from`; default: the stage's start_yaw when
                                       // `from` is its start stance, else square to the poles
  size_t max_expansions = 200000;      // gives up (as no route) beyond this
  // The most memory the search's states and queue may take (an estimate from their
  // counts); the search gives up, saying so, when it is reached.
  size_t max_search_bytes = size_t{1} << 30;
  std::vector<RoutineItem> prefix;     // items danced from `from` first: the route starts where they end
                                       // (route_performance writes them before the planned moves)
};

struct RouteMove {
  RoutineItem item;       // left_pole and right_pole both set: the stance after the move
  double duration = 0.0;  // seconds, from the posers' defaults
};

// The first gap a route could not cross.
struct RouteGap {
  int from_pole = -1, to_pole = -1;
  double distance = 0.0, rise = 0.0;  // between the pole tops: horizontal, to minus from height
  double least_v0 = 0.0;              // a jump across needs at least this launch speed
  double longest_step = 0.0;          // the longest step (support to new pole) that worked, m
};

struct RouteResult {
  bool feasible = false;
  double cost = 0.0;       // in the measure of `prefer` (seconds, steps or jumps)
  double duration = 0.0;   // seconds
  std::vector<RouteMove> moves;
  size_t expanded = 0;     // states expanded
  size_t generated = 0;    // moves generated in full
  std::optional<RouteGap> gap;
  bool bad_request = false;  // the request itself is wrong (unknown pole, bad V0)
  // The search stopped at its bound (max_expansions or max_search_bytes) before finding
  // a route or running out of moves: no claim that there is none.
  bool gave_up = false;
  double seconds = 0.0;      // time spent searching
  std::optional<Error> error;  // set when !feasible
};

RouteResult plan_route(const RouteRequest& request);

// The stance farthest from the stage's start: the pole farthest from the start poles'
// middle and its nearest neighbour, the left foot on the one further along +X.
RouteStance far_corner_stance(const Performance& stage);

// The stage of the request with the planned routine, the start stance `from` and the
// generated keys. Error (one line) when the routine does not generate.
std::optional<Error> route_performance(const RouteRequest& request, const RouteResult& result,
                                             Performance* out);

// For editors (no rendering here): the stance (left and right pole ids) `performance`'s
// routine ends on, generated on its stage ({-1, -1} when it does not generate).
RouteStance routine_end_stance(const Performance& performance);
// Plans from the end of `performance`'s routine (its start stance, start yaw and every
// item, generated on its stage) to the goal stance `to`; `options` gives via, max_v0,
// prefer and max_expansions (its stage, from, to, start_yaw and prefix are replaced).
// The moves are the items to append to the routine. The request the plan answers, for
// route_performance, is options with those replaced.
RouteResult plan_route_after_routine(const Performance& performance, RouteStance to, const RouteRequest& options = {});
// The plan as a path over the pole tops: the midpoint of the two pole tops under the
// feet (world metres, y up) at `from` and after every move, moves.size() + 1 points (a
// stance on an unknown pole is left out). For drawing a plan before it is accepted.
std::vector<glm::vec3> route_path(const Performance& stage, RouteStance from, const RouteResult& result);

// For tests: every move the planner considers from the end of `routine` (generated on
// request.stage from request.from), with its cost in time; `jump_variant` 0 is the
// fastest arc, 1 the fallback. Moves that fail the cheap checks are left out; the rest
// may still fail to generate.
struct RouteCandidate {
  RouteMove move;
  int variant = 0;
};
std::vector<RouteCandidate> route_candidates(const RouteRequest& request, const std::vector<RoutineItem>& routine);

}  // namespace meihua
