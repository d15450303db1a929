// core/route/route.h: plans are feasible move by move when regenerated and sampled, optimal
// against a brute-force search on small stages, and a missing route names its gap.
#include "core/route/route.h"

#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/choreography/jump.h"
#include "core/anim/sampler.h"
#include "core/route/stage_layout.h"

#include <gtest/gtest.h>

#include <tuple>

#include <cmath>
#include <functional>

namespace meihua {
namespace {

Performance stage_of(const char* spec, uint32_t seed = 1) {
  StageLayoutSpec s;
  EXPECT_FALSE(parse_stage_layout(spec, &s));
  s.seed = seed;
  return make_new_performance(make_stage_layout(s), spec);
}

RouteRequest request_on(const Performance& stage, RouteStance from, RouteStance to) {
  RouteRequest rq;
  rq.stage = &stage;
  rq.from = from;
  rq.to = to;
  return rq;
}

// Regenerates the plan as a performance and samples it: at the end of every move each
// foot is planted on the pole the plan names; at every frame no leg falls short.
void expect_feasible(const RouteRequest& rq, const RouteResult& r) {
  ASSERT_TRUE(r.feasible) << message_of(r.error);
  Performance p;
  const auto err = route_performance(rq, r, &p);
  ASSERT_FALSE(err) << err->message;
  std::vector<ChoreographyState> states;
  Performance again = p;
  ASSERT_FALSE(generate_timeline(again, Skeleton(), &states));
  ASSERT_EQ(states.size(), r.moves.size() + 1);
  const Skeleton sk;
  double expected_end = states[0].body_t;
  for (size_t i = 0; i < r.moves.size(); ++i) {
    const double t = states[i + 1].body_t;
    expected_end += r.moves[i].duration;
    EXPECT_NEAR(t, expected_end, 1e-6) << "move " << i << ": the planned duration is the generated one";
    PoseSample s;
    ASSERT_TRUE((SamplePoseJob{&p, &sk, t, true, &s}).run());
    EXPECT_EQ(s.planted[0], r.moves[i].item.left_pole) << "move " << i << " " << r.moves[i].item.name;
    EXPECT_EQ(s.planted[1], r.moves[i].item.right_pole) << "move " << i << " " << r.moves[i].item.name;
  }
  const int frames = frame_count(p.timeline.duration(), p.fps);
  for (int f = 0; f < frames; ++f) {
    PoseSample s;
    ASSERT_TRUE((SamplePoseJob{&p, &sk, f / p.fps, true, &s}).run());
    for (size_t limb = 0; limb < s.ik.size(); ++limb) {
      ASSERT_LT(s.ik[limb].shortfall, 1e-3f) << "frame " << f << " limb " << limb;
    }
  }
  EXPECT_EQ(p.routine.size(), r.moves.size());
}

TEST(Route, DemoStartToTheLastPoles) {
  const Performance demo = make_demo_routine();
  RouteRequest rq = request_on(demo, {demo.start_left_pole, demo.start_right_pole}, {19, 20});
  const RouteResult r = plan_route(rq);
  ASSERT_TRUE(r.feasible) << message_of(r.error);
  EXPECT_GT(r.moves.size(), 3u);
  EXPECT_GT(r.expanded, 0u);
  EXPECT_NEAR(r.cost, r.duration, 1e-9);
  expect_feasible(rq, r);
  const RouteMove& last = r.moves.back();
  EXPECT_EQ(last.item.left_pole, 19);
  EXPECT_EQ(last.item.right_pole, 20);
}

TEST(Route, ViaPolesAreVisitedInOrder) {
  const Performance demo = make_demo_routine();
  RouteRequest rq = request_on(demo, {1, 0}, {13, 12});
  rq.via = {6, 10};
  const RouteResult r = plan_route(rq);
  ASSERT_TRUE(r.feasible) << message_of(r.error);
  size_t k = 0;
  for (const RouteMove& m : r.moves) {
    if (k < rq.via.size() && (m.item.left_pole == rq.via[k] || m.item.right_pole == rq.via[k])) ++k;
  }
  EXPECT_EQ(k, rq.via.size());
  expect_feasible(rq, r);
  // Without the via poles the route is no longer.
  rq.via.clear();
  const RouteResult direct = plan_route(rq);
  ASSERT_TRUE(direct.feasible);
  EXPECT_LE(direct.cost, r.cost + 1e-9);
}

// Many via poles: the legs are planned one after another, so 24 scattered via poles (and
// 49 neighbouring ones, back and forth) are a few thousand states, every via pole is
// visited in order and the whole plan samples without a short limb.
TEST(Route, ManyViaPolesArePlannedLegByLeg) {
  const Performance demo = make_demo_routine();
  for (const std::vector<int>& via :
       {std::vector<int>{5, 17, 3, 9, 14, 2, 20, 7, 11, 4, 18, 6, 15, 8, 19, 10, 16, 12, 1, 13, 3, 9, 20, 0},
        std::vector<int>{2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 19, 18, 17, 16, 15, 14,
                         13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14}}) {
    RouteRequest rq = request_on(demo, {1, 0}, {13, 12});
    rq.via = via;
    const RouteResult r = plan_route(rq);
    ASSERT_TRUE(r.feasible) << message_of(r.error);
    // (One stance may pass several via poles in a row: both feet on them.)
    size_t k = 0;
    for (const RouteMove& m : r.moves) {
      while (k < rq.via.size() && (m.item.left_pole == rq.via[k] || m.item.right_pole == rq.via[k])) ++k;
    }
    EXPECT_EQ(k, rq.via.size());
    EXPECT_LT(r.expanded, 20000u);
    expect_feasible(rq, r);
  }
}

// At its bound the search says it gave up, after how many states and how long, and
// claims no gap it did not find.
TEST(Route, AtItsBoundTheSearchSaysItGaveUp) {
  const Performance demo = make_demo_routine();
  RouteRequest rq = request_on(demo, {1, 0}, {13, 12});
  rq.max_expansions = 10;
  RouteResult r = plan_route(rq);
  ASSERT_FALSE(r.feasible);
  EXPECT_TRUE(r.gave_up);
  EXPECT_FALSE(r.gap.has_value());
  const std::string m = message_of(r.error);
  EXPECT_NE(m.find("the search gave up after 10 states and "), std::string::npos) << m;
  EXPECT_NE(m.find(" s (its bound of 10 states)"), std::string::npos) << m;
  EXPECT_EQ(m.find("cannot be crossed"), std::string::npos) << m;
  rq.max_expansions = 200000;
  rq.max_search_bytes = 1;  // any state is more
  r = plan_route(rq);
  ASSERT_FALSE(r.feasible);
  EXPECT_TRUE(r.gave_up);
  EXPECT_NE(message_of(r.error).find("(its memory bound"), std::string::npos) << message_of(r.error);
  // With a via pole, the leg says which.
  rq.max_search_bytes = size_t{1} << 30;
  rq.max_expansions = 3;
  rq.via = {6};
  r = plan_route(rq);
  ASSERT_FALSE(r.feasible);
  EXPECT_EQ(message_of(r.error).rfind("leg 1 (to via pole 6): no route to poles 13 and 12 found: the search gave up", 0), 0u)
      << message_of(r.error);
}

// The plans of a few requests on the demo, move by move, with the states the search
// expanded: a refactoring of the planner must keep them exactly.
TEST(Route, PlansOnTheDemoAreUnchanged) {
  const Performance demo = make_demo_routine();
  struct Case {
    RouteStance from, to;
    RoutePrefer prefer;
    double cost;
    size_t expanded;
    std::vector<std::tuple<std::string, int, int>> moves;  // name, left pole, right pole
  };
  const std::vector<Case> cases = {
      {{1, 0}, {19, 20}, RoutePrefer::time, 10.658571, 151,
       {{"pole", 4, 4}, {"pole", 7, 9}, {"pole", 11, 11}, {"pole", 17, 20}, {"standing", 19, 20}}},
      {{0, 1}, {13, 12}, RoutePrefer::jumps, 3.0, 16132,
       {{"AS3", 2, 1}, {"AS5", 2, 2}, {"AS3", 4, 2}, {"pole", 7, 8}, {"pole", 11, 11}, {"pole", 13, 12}}},
      {{1, 0}, {8, 9}, RoutePrefer::steps, 0.0, 3, {{"pole", 4, 4}, {"pole", 8, 9}}},
  };
  for (const Case& c : cases) {
    RouteRequest rq = request_on(demo, c.from, c.to);
    rq.prefer = c.prefer;
    const RouteResult r = plan_route(rq);
    ASSERT_TRUE(r.feasible) << message_of(r.error);
    EXPECT_NEAR(r.cost, c.cost, 1e-6);
    EXPECT_EQ(r.expanded, c.expanded);
    ASSERT_EQ(r.moves.size(), c.moves.size());
    for (size_t i = 0; i < r.moves.size(); ++i) {
      EXPECT_EQ(r.moves[i].item.name, std::get<0>(c.moves[i])) << i;
      EXPECT_EQ(r.moves[i].item.left_pole, std::get<1>(c.moves[i])) << i;
      EXPECT_EQ(r.moves[i].item.right_pole, std::get<2>(c.moves[i])) << i;
    }
  }
}

TEST(Route, PreferStepsAndJumpsCountThem) {
  const Performance stage = stage_of("grid:4x3");
  for (RoutePrefer prefer : {RoutePrefer::time, RoutePrefer::steps, RoutePrefer::jumps}) {
    RouteRequest rq = request_on(stage, {0, 1}, {10, 11});
    rq.prefer = prefer;
    const RouteResult r = plan_route(rq);
    ASSERT_TRUE(r.feasible) << message_of(r.error);
    int steps = 0, jumps = 0;
    for (const RouteMove& m : r.moves) (m.item.kind == RoutineItem::Kind::jump ? jumps : steps)++;
    if (prefer == RoutePrefer::steps) {
      EXPECT_EQ(r.cost, steps);
    } else if (prefer == RoutePrefer::jumps) {
      EXPECT_EQ(r.cost, jumps);
    } else {
      EXPECT_NEAR(r.cost, r.duration, 1e-9);
    }
    expect_feasible(rq, r);
  }
}

// Brute force: every sequence of candidate moves (generated in full with the public
// choreographer, no states merged), depth-first, cut at `bound`; the least cost found,
// in the planner's order: the measure asked for, then time.
struct Brute {
  struct Cost {
    double primary = INFINITY, time = INFINITY;
    bool below(const Cost& o) const {  // *this < o, with a tolerance
      if (primary < o.primary - 1e-6) return true;
      if (primary > o.primary + 1e-6) return false;
      return time < o.time - 1e-6;
    }
  };
  const RouteRequest& rq;
  Skeleton sk;
  Cost best;
  Cost bound;
  size_t tried = 0;

  double cost_of(const RouteMove& m) const {
    switch (rq.prefer) {
      case RoutePrefer::time: return m.duration;
      case RoutePrefer::steps: return m.item.kind == RoutineItem::Kind::jump ? 0.0 : 1.0;
      case RoutePrefer::jumps: return m.item.kind == RoutineItem::Kind::jump ? 1.0 : 0.0;
    }
    return 0.0;
  }
  bool within(double cost, double time) const { return !bound.below(Cost{cost, time}); }

  void search(std::vector<RoutineItem>& routine, ChoreographyState st, Timeline tail, double cost, double time,
              size_t via) {
    const int l = st.pose.feet[0].pole, r = st.pose.feet[1].pole;
    while (via < rq.via.size() && (rq.via[via] == l || rq.via[via] == r)) ++via;
    if (via == rq.via.size() && l == rq.to.left && r == rq.to.right) {
      const Cost c{cost, time};
      if (!c.below(best) || !samples_clean(routine)) return;
      if (c.below(best)) best = c;
      if (c.below(bound)) bound = c;
      return;
    }
    if (time > 40.0) return;
    const auto candidates = route_candidates(rq, routine);
    for (size_t i = 0; i < candidates.size(); ++i) {
      const RouteCandidate& c = candidates[i];
      if (c.variant != 0) continue;
      const RouteMove* move = &c.move;
      ChoreographyState s2 = st;
      Timeline t2 = tail;
      bool ok = within(cost + cost_of(*move), time + move->duration) && generate(*move, routine.size(), s2, t2);
      if (!ok && move->item.kind == RoutineItem::Kind::jump && i + 1 < candidates.size() &&
          candidates[i + 1].variant == 1) {
        move = &candidates[i + 1].move;
        s2 = st;
        t2 = tail;
        ok = within(cost + cost_of(*move), time + move->duration) && generate(*move, routine.size(), s2, t2);
      }
      if (!ok) continue;
      routine.push_back(move->item);
      search(routine, s2, t2, cost + cost_of(*move), time + move->duration, via);
      routine.pop_back();
    }
  }

  // The whole sequence as a performance, sampled at every frame with the joint-limited
  // IK: no limb more than 1 mm short (the planner's own last check).
  bool samples_clean(const std::vector<RoutineItem>& routine) const {
    RouteResult plan;
    for (const RoutineItem& it : routine) plan.moves.push_back({it, 0.0});
    Performance p;
    if (route_performance(rq, plan, &p)) return false;
    const int frames = frame_count(p.timeline.duration(), p.fps);
    for (int f = 0; f < frames; ++f) {
      PoseSample s;
      if (!(SamplePoseJob{&p, &sk, f / p.fps, true, &s}).run()) return false;
      for (const IkResult& ik : s.ik) {
        if (ik.shortfall >= 1e-3f) return false;
      }
    }
    return true;
  }

  bool generate(const RouteMove& m, size_t index, ChoreographyState& s, Timeline& tail) {
    ++tried;
    const double t0 = s.body_t;
    if (generate_item(*rq.stage, m.item, static_cast<int>(index), sk, s, tail)) return false;
    Performance p;
    p.fps = rq.stage->fps;
    p.g = rq.stage->g;
    p.timeline = tail;
    if (check_reach(p, sk, 1.0 / p.fps, t0, s.body_t)) return false;
    return s.pose.feet[0].pole == m.item.left_pole && s.pose.feet[1].pole == m.item.right_pole;
  }
};

const char* prefer_name(RoutePrefer p) {
  return p == RoutePrefer::time ? "time" : p == RoutePrefer::steps ? "steps" : "jumps";
}

// The planner's plan costs what the brute force's best costs (the measure, then time),
// and the plan is feasible when regenerated and sampled.
void expect_optimal(const Performance& stage, RouteStance from, RouteStance to, RoutePrefer prefer,
                    std::vector<int> via = {}, double max_v0 = 5.0) {
  RouteRequest rq = request_on(stage, from, to);
  rq.prefer = prefer;
  rq.via = via;
  rq.max_v0 = max_v0;
  const RouteResult r = plan_route(rq);
  ASSERT_TRUE(r.feasible) << stage.name << " prefer " << prefer_name(prefer) << ": " << message_of(r.error);
  Brute brute{rq, Skeleton(), {}, {r.cost + 1e-6, r.duration + 1e-6}};
  Performance start = stage;
  start.start_left_pole = from.left;
  start.start_right_pole = from.right;
  Timeline tail;
  const auto st = start_state(start, brute.sk, &tail);
  ASSERT_TRUE(st);
  std::vector<RoutineItem> routine;
  brute.search(routine, *st, tail, 0.0, 0.0, 0);
  const std::string what = stage.name + " prefer " + prefer_name(prefer) + ": " + std::to_string(r.moves.size()) +
                           " moves, brute force tried " + std::to_string(brute.tried);
  EXPECT_NEAR(brute.best.primary, r.cost, 1e-6) << what;
  EXPECT_NEAR(brute.best.time, r.duration, 1e-6) << what;
  expect_feasible(rq, r);
}

TEST(RouteOptimal, LineOfSix) {
  const Performance s = stage_of("line:6");
  expect_optimal(s, {0, 1}, {3, 4}, RoutePrefer::time);
}

TEST(RouteOptimal, GridTwoByFour) {
  const Performance s = stage_of("grid:2x4");
  expect_optimal(s, {0, 1}, {6, 7}, RoutePrefer::time);
}

TEST(Route, FewestJumpsNeverHasMoreJumpsThanFastest) {
  const Performance s = stage_of("grid:2x4");
  RouteRequest rq = request_on(s, {0, 1}, {6, 7});
  const RouteResult fast = plan_route(rq);
  rq.prefer = RoutePrefer::jumps;
  const RouteResult few = plan_route(rq);
  ASSERT_TRUE(fast.feasible && few.feasible);
  int fast_jumps = 0;
  for (const RouteMove& m : fast.moves) fast_jumps += m.item.kind == RoutineItem::Kind::jump;
  EXPECT_LE(few.cost, fast_jumps);
  EXPECT_GE(few.duration, fast.duration - 1e-9);
  expect_feasible(rq, few);
}

TEST(RouteOptimal, RandomStagesOfEight) {
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const Performance s = stage_of("random:8", seed);
    expect_optimal(s, {0, 1}, far_corner_stance(s), RoutePrefer::time);
  }
}

void expect_optimal_on_small_stages(RoutePrefer prefer) {
  const Performance line = stage_of("line:6");
  expect_optimal(line, {0, 1}, {4, 5}, prefer);
  const Performance grid = stage_of("grid:2x4");
  expect_optimal(grid, {0, 1}, {6, 7}, prefer);
  for (uint32_t seed : {7u, 8u, 9u}) {
    SCOPED_TRACE("random:7 seed " + std::to_string(seed));
    const Performance s = stage_of("random:7", seed);
    expect_optimal(s, {0, 1}, far_corner_stance(s), prefer);
  }
}

TEST(RouteOptimal, PreferTimeOnSmallStages) { expect_optimal_on_small_stages(RoutePrefer::time); }
TEST(RouteOptimal, PreferStepsOnSmallStages) { expect_optimal_on_small_stages(RoutePrefer::steps); }
TEST(RouteOptimal, PreferJumpsOnSmallStages) {
  // Fewest jumps lets the brute force walk every step-only route no slower than the
  // plan: smaller stages than for the other measures.
  const Performance line = stage_of("line:5");
  expect_optimal(line, {0, 1}, {3, 4}, RoutePrefer::jumps);
  const Performance grid = stage_of("grid:2x3");
  expect_optimal(grid, {0, 1}, {4, 5}, RoutePrefer::jumps);
  for (uint32_t seed : {7u, 8u}) {
    SCOPED_TRACE("random:6 seed " + std::to_string(seed));
    const Performance s = stage_of("random:6", seed);
    expect_optimal(s, {0, 1}, far_corner_stance(s), RoutePrefer::jumps);
  }
}

TEST(RouteOptimal, LowLaunchSpeed) {
  // At 3.5 m/s the longer hops are out of reach: steps carry more of the route.
  for (RoutePrefer prefer : {RoutePrefer::time, RoutePrefer::steps}) {
    SCOPED_TRACE(prefer_name(prefer));
    const Performance s = stage_of("grid:2x4");
    expect_optimal(s, {0, 1}, {6, 7}, prefer, {}, 3.5);
  }
}

TEST(RouteOptimal, ThroughAVia) {
  const Performance s = stage_of("grid:3x2");
  expect_optimal(s, {0, 1}, {4, 5}, RoutePrefer::time, {2});
}

TEST(Route, NoRouteNamesTheGap) {
  // Two pairs of poles 3.5 m apart: no step reaches, and V0 3 m/s jumps 0.9 m at most.
  Performance stage = stage_of("line:2");
  Pole a = stage.poles[0], b = stage.poles[1];
  a.id = 2;
  b.id = 3;
  a.ground.y += 3.5f;
  b.ground.y += 3.5f;
  stage.poles.push_back(a);
  stage.poles.push_back(b);
  RouteRequest rq = request_on(stage, {0, 1}, {2, 3});
  rq.max_v0 = 3.0;
  const RouteResult r = plan_route(rq);
  ASSERT_FALSE(r.feasible);
  ASSERT_TRUE(r.gap);
  EXPECT_FALSE(r.bad_request);
  EXPECT_NEAR(r.gap->distance, 3.5, 1e-4);
  EXPECT_NEAR(r.gap->least_v0, least_launch_speed(3.5, 0.0, stage.g), 1e-6);
  EXPECT_GT(r.gap->least_v0, 3.0);
  EXPECT_TRUE(r.gap->from_pole == 0 || r.gap->from_pole == 1);
  EXPECT_TRUE(r.gap->to_pole == 2 || r.gap->to_pole == 3);
  EXPECT_NE(message_of(r.error).find("(distance 3.50 m, rise 0.00 m)"), std::string::npos) << message_of(r.error);
  EXPECT_NE(message_of(r.error).find("a jump needs v0 5.86 m/s (--max-v0 3.00)"), std::string::npos) << message_of(r.error);
  EXPECT_NE(message_of(r.error).find("a step a reach of 3.50 m (the longest step here reached"), std::string::npos) << message_of(r.error);
  EXPECT_NE(message_of(r.error).find("the gap from pole " + std::to_string(r.gap->from_pole) + " to pole " +
                         std::to_string(r.gap->to_pole)),
            std::string::npos)
      << message_of(r.error);
  // With that V0 it crosses.
  rq.max_v0 = 6.5;
  const RouteResult ok = plan_route(rq);
  EXPECT_TRUE(ok.feasible) << message_of(ok.error);
}

TEST(Route, BadRequestsAreRefused) {
  const Performance demo = make_demo_routine();
  RouteRequest rq = request_on(demo, {1, 0}, {99, 20});
  RouteResult r = plan_route(rq);
  EXPECT_TRUE(r.bad_request);
  EXPECT_NE(message_of(r.error).find("no pole 99"), std::string::npos) << message_of(r.error);
  rq.to = {19, 20};
  rq.max_v0 = -1;
  r = plan_route(rq);
  EXPECT_TRUE(r.bad_request);
  rq.max_v0 = 5;
  rq.from = {1, 20};  // 8 m apart: nobody stands there
  r = plan_route(rq);
  EXPECT_TRUE(r.bad_request);
  EXPECT_NE(message_of(r.error).find("cannot stand"), std::string::npos) << message_of(r.error);
}

TEST(Route, StartIsTheGoal) {
  const Performance demo = make_demo_routine();
  RouteRequest rq = request_on(demo, {1, 0}, {1, 0});
  const RouteResult r = plan_route(rq);
  ASSERT_TRUE(r.feasible);
  EXPECT_TRUE(r.moves.empty());
  EXPECT_EQ(r.cost, 0.0);
}

TEST(Route, PlanAfterTheRoutineAndItsPath) {
  const Performance demo = make_demo_routine();
  ASSERT_FALSE(demo.routine.empty());
  const RouteStance end = routine_end_stance(demo);
  ASSERT_GE(end.left, 0);
  ASSERT_GE(end.right, 0);
  // The goal: the pair farthest from where the routine ends, by the poles' ids.
  const RouteStance goal = end == RouteStance{19, 20} ? RouteStance{1, 0} : RouteStance{19, 20};
  const RouteResult r = plan_route_after_routine(demo, goal);
  ASSERT_TRUE(r.feasible) << message_of(r.error);
  ASSERT_FALSE(r.moves.empty());
  EXPECT_EQ(r.moves.back().item.left_pole, goal.left);
  EXPECT_EQ(r.moves.back().item.right_pole, goal.right);
  // Appended to the routine, the moves generate and the feet end on the goal poles.
  Performance appended = demo;
  for (const RouteMove& m : r.moves) appended.routine.push_back(m.item);
  std::vector<ChoreographyState> states;
  ASSERT_FALSE(generate_timeline(appended, Skeleton(), &states));
  EXPECT_EQ(states.back().pose.feet[0].pole, goal.left);
  EXPECT_EQ(states.back().pose.feet[1].pole, goal.right);
  EXPECT_EQ(routine_end_stance(appended), goal);
  // route_performance writes the routine and then the plan.
  RouteRequest rq = request_on(demo, {demo.start_left_pole, demo.start_right_pole}, goal);
  rq.start_yaw = demo.start_yaw;
  rq.prefix = demo.routine;
  Performance written;
  ASSERT_FALSE(route_performance(rq, r, &written));
  EXPECT_EQ(written.routine.size(), demo.routine.size() + r.moves.size());
  // The path: the midpoint of the pole tops at the end stance and after every move.
  const std::vector<glm::vec3> path = route_path(demo, end, r);
  ASSERT_EQ(path.size(), r.moves.size() + 1);
  auto mid = [&](int l, int rr) { return 0.5f * (demo.find_pole(l)->top() + demo.find_pole(rr)->top()); };
  EXPECT_LT(glm::length(path.front() - mid(end.left, end.right)), 1e-5f);
  for (size_t i = 0; i < r.moves.size(); ++i) {
    EXPECT_LT(glm::length(path[i + 1] - mid(r.moves[i].item.left_pole, r.moves[i].item.right_pole)), 1e-5f) << i;
  }
  // A routine that does not generate: no stance, and the plan says why.
  Performance broken = demo;
  RoutineItem unknown;
  unknown.kind = RoutineItem::Kind::action;
  unknown.name = "AS2";
  unknown.left_pole = 999;
  unknown.right_pole = demo.start_right_pole;
  broken.routine.insert(broken.routine.begin(), unknown);
  EXPECT_EQ(routine_end_stance(broken), (RouteStance{-1, -1}));
  const RouteResult bad = plan_route_after_routine(broken, goal);
  EXPECT_FALSE(bad.feasible);
  EXPECT_TRUE(bad.bad_request);
  EXPECT_NE(message_of(bad.error).find("the routine before the route does not generate"), std::string::npos) << message_of(bad.error);
}

TEST(Route, TwoHundredPolesCornerToCorner) {
  const Performance s = stage_of("random:200");
  RouteRequest rq = request_on(s, {s.start_left_pole, s.start_right_pole}, far_corner_stance(s));
  const RouteResult r = plan_route(rq);
  ASSERT_TRUE(r.feasible) << message_of(r.error);
  expect_feasible(rq, r);
}

}  // namespace
}  // namespace meihua
