#include "core/choreography/jump.h"
#include "core/anim/timeline.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace meihua {
namespace {

constexpr double kG = 9.81;
constexpr double kPiD = 3.14159265358979323846;

JumpSolution solve(double r, double v0, double rise = 0.0, double g = kG, bool* ok = nullptr) {
  JumpSolution s;
  JumpJob job{r, rise, v0, g, &s};
  const bool reached = job.run();
  if (ok) *ok = reached;
  return s;
}

TEST(JumpJob, Validation) {
  JumpSolution s;
  EXPECT_TRUE((JumpJob{2.0, 0.0, 5.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, 0.0, 5.0, kG, nullptr}.validate()));
  EXPECT_FALSE((JumpJob{-1.0, 0.0, 5.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, 0.0, 0.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, 0.0, -5.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, 0.0, 5.0, 0.0, &s}.validate()));
  EXPECT_FALSE((JumpJob{std::nan(""), 0.0, 5.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, INFINITY, 5.0, kG, &s}.validate()));
  EXPECT_FALSE((JumpJob{2.0, 0.0, 5.0, kG, nullptr}.run()));
}

// The thesis's formulas (chapter 5.3 of the thesis in docs/references.md): R = V0² sin 2θ / g, H = V0² sin² θ / (2g).
TEST(JumpJob, LevelJumpMatchesTheSeed) {
  const double r = 2.0, v0 = 5.0;
  bool ok = false;
  const JumpSolution s = solve(r, v0, 0.0, kG, &ok);
  ASSERT_TRUE(ok);
  ASSERT_TRUE(s.reachable);
  const double low = 0.5 * std::asin(r * kG / (v0 * v0));
  EXPECT_NEAR(s.low.theta, low, 1e-12);
  EXPECT_NEAR(s.high.theta, kPiD / 2 - low, 1e-12);
  EXPECT_NEAR(s.low.theta * 180.0 / kPiD, 25.8511, 1e-3);
  EXPECT_NEAR(s.high.theta * 180.0 / kPiD, 64.1489, 1e-3);
  for (const JumpArc* a : {&s.low, &s.high}) {
    EXPECT_NEAR(v0 * v0 * std::sin(2 * a->theta) / kG, r, 1e-12);
    EXPECT_NEAR(a->apex, v0 * v0 * std::sin(a->theta) * std::sin(a->theta) / (2 * kG), 1e-12);
    // Level flight: T = 2 V0 sin θ / g, apex at half time.
    EXPECT_NEAR(a->flight_time, 2 * v0 * std::sin(a->theta) / kG, 1e-12);
    EXPECT_NEAR(a->apex_time, a->flight_time / 2, 1e-12);
    EXPECT_NEAR(a->vx * a->flight_time, r, 1e-12);
  }
  EXPECT_LT(s.low.apex, s.high.apex);
  EXPECT_NEAR(s.least_v0, std::sqrt(kG * r), 1e-12);
}

TEST(JumpJob, RiseReducesToLevelAndLandsOnTheRise) {
  const JumpSolution level = solve(1.6, 4.5);
  const JumpSolution tiny = solve(1.6, 4.5, 1e-10);
  EXPECT_NEAR(tiny.low.theta, level.low.theta, 1e-9);
  EXPECT_NEAR(tiny.high.theta, level.high.theta, 1e-9);
  EXPECT_NEAR(tiny.low.flight_time, level.low.flight_time, 1e-9);
  for (double rise : {-0.8, -0.3, 0.25, 0.6}) {
    bool ok = false;
    const JumpSolution s = solve(1.6, 5.0, rise, kG, &ok);
    ASSERT_TRUE(ok) << rise;
    for (const JumpArc* a : {&s.low, &s.high}) {
      // The projectile reaches (R, dh) at T, and T = R / (V0 cos θ).
      const double t = a->flight_time;
      EXPECT_NEAR(a->vx * t, 1.6, 1e-12);
      EXPECT_NEAR(a->vy * t - 0.5 * kG * t * t, rise, 1e-12) << rise;
      EXPECT_NEAR(std::hypot(a->vx, a->vy), 5.0, 1e-12);
    }
    EXPECT_LT(s.low.theta, s.high.theta);
  }
  // Jumping down steeply, the low root can point below the horizontal: no apex.
  const JumpSolution down = solve(1.0, 6.0, -2.0);
  ASSERT_TRUE(down.reachable);
  EXPECT_LT(down.low.theta, 0.0);
  EXPECT_EQ(down.low.apex, 0.0);
}

TEST(JumpJob, UnreachableGivesTheLeastSpeed) {
  bool ok = true;
  const JumpSolution s = solve(3.0, 4.0, 0.0, kG, &ok);
  EXPECT_FALSE(ok);
  EXPECT_FALSE(s.reachable);
  EXPECT_NEAR(s.least_v0, std::sqrt(kG * 3.0), 1e-12);
  const std::string msg = unreachable_jump_message("pole 3", "poles 7 and 8", 3.0, 0.0, 4.0, kG);
  EXPECT_NE(msg.find("pole 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("to poles 7 and 8"), std::string::npos) << msg;
  EXPECT_NE(msg.find("least v0 5.42 m/s"), std::string::npos) << msg;
  EXPECT_EQ(unreachable_jump_message(3, 7, 3.0, 0.0, 4.0, kG),
            "jump from pole 3 to pole 7 (distance 3.00 m, rise 0.00 m) is out of reach at v0 4.00 m/s: least v0 5.42 m/s");
  // With a rise: the least speed is sqrt(g (dh + sqrt(R² + dh²))) - just below fails,
  // just above reaches with both roots together.
  const double r = 1.7, rise = 0.5;
  const double least = least_launch_speed(r, rise, kG);
  EXPECT_NEAR(least * least, kG * (rise + std::sqrt(r * r + rise * rise)), 1e-12);
  EXPECT_FALSE(solve(r, least * (1 - 1e-6), rise).reachable);
  const JumpSolution edge = solve(r, least * (1 + 1e-9), rise);
  ASSERT_TRUE(edge.reachable);
  EXPECT_NEAR(edge.low.theta, edge.high.theta, 1e-3);
}

TEST(JumpJob, VerticalJump) {
  const JumpSolution s = solve(0.0, 3.0, 0.2);
  ASSERT_TRUE(s.reachable);
  EXPECT_NEAR(s.high.theta, kPiD / 2, 1e-12);
  EXPECT_NEAR(s.high.apex, 9.0 / (2 * kG), 1e-12);
  const double t = s.high.flight_time;
  EXPECT_NEAR(3.0 * t - 0.5 * kG * t * t, 0.2, 1e-12);
  EXPECT_GT(s.high.flight_time, s.low.flight_time);
  EXPECT_FALSE(solve(0.0, 1.0, 0.2).reachable);  // 1 m/s rises only 0.05 m
  const JumpSolution hop = solve(0.0, 2.0, 0.0);
  EXPECT_NEAR(hop.low.flight_time, 4.0 / kG, 1e-12);
}

// The timeline's ballistic segment over the flight time is the same projectile: the
// pelvis path from evaluate_track reaches H above take-off at V0 sin θ / g.
TEST(JumpJob, BallisticTrackFollowsTheArc) {
  const double r = 1.4, rise = 0.3, v0 = 4.2;
  const JumpSolution s = solve(r, v0, rise);
  ASSERT_TRUE(s.reachable);
  for (const JumpArc* a : {&s.low, &s.high}) {
    std::vector<Key> keys(2);
    keys[0].time = 2.0;
    keys[0].position = {0.5f, 1.8f, -0.2f};
    keys[0].interp = Interp::ballistic;
    // Travel along (3, 4)/5 in xz.
    keys[1].time = 2.0 + a->flight_time;
    keys[1].position = keys[0].position + glm::vec3(0.6f * r, rise, 0.8f * r);
    const TrackValue apex = evaluate_track(keys, 2.0 + a->apex_time, kG);
    EXPECT_NEAR(apex.position.y - keys[0].position.y, a->apex, 2e-5);
    EXPECT_NEAR(std::hypot(apex.position.x - 0.5f, apex.position.z + 0.2f), a->vx * a->apex_time, 2e-5);
    double highest = -1e9;
    for (int i = 0; i <= 400; ++i) {
      const double t = 2.0 + a->flight_time * i / 400.0;
      highest = std::max(highest, double(evaluate_track(keys, t, kG).position.y));
    }
    EXPECT_NEAR(highest - keys[0].position.y, a->apex, 2e-4);
    EXPECT_LE(highest - keys[0].position.y, a->apex + 2e-5);
  }
}

}  // namespace
}  // namespace meihua
