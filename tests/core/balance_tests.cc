// anim/balance: the segment table, the centre of mass against closed forms and a
// published standing value, and the signed distance from a support of pole-top discs.
#include "core/anim/balance.h"
#include "core/anim/sampler.h"
#include "core/choreography/demo_performance.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

namespace meihua {
namespace {

std::vector<glm::mat4> bind_model(const Skeleton& s) { return {s.bind_model().begin(), s.bind_model().end()}; }

TEST(BodySegments, TheTableIsWhole) {
  float sum = 0.0f;
  for (const BodySegment& s : body_segments()) {
    EXPECT_GT(s.mass_fraction, 0.0f) << s.name;
    EXPECT_GE(s.com_fraction, 0.0f) << s.name;
    EXPECT_LE(s.com_fraction, 1.0f) << s.name;
    sum += s.mass_fraction;
  }
  EXPECT_NEAR(sum, 1.0f, 1e-4f);
  EXPECT_EQ(body_segments().size(), 14u);
}

// Standing, a person's centre of mass lies at about 55-57 % of the stature, on the
// body's plane of symmetry. The bind pose is a T-pose, which lifts it a little.
TEST(CentreOfMass, BindPoseStandsWhereBodiesDo) {
  for (float height : {1.6f, 1.7f, 1.85f}) {
    const Skeleton s({height});
    const CentreOfMass c = centre_of_mass(s, bind_model(s), 70.0f);
    EXPECT_NEAR(c.position.x, 0.0f, 1e-5f) << "left and right are mirrored";
    EXPECT_GT(c.position.y / height, 0.54f);
    EXPECT_LT(c.position.y / height, 0.59f);
    EXPECT_NEAR(c.position.z / height, 0.0f, 0.02f);
    EXPECT_FLOAT_EQ(c.mass, 70.0f);
  }
}

TEST(CentreOfMass, MovesWithTheWholeBody) {
  const Skeleton s;
  std::vector<glm::mat4> model = bind_model(s);
  const glm::vec3 before = centre_of_mass(s, model, 60.0f).position;
  const glm::mat4 shift = glm::translate(glm::mat4(1.0f), glm::vec3(2.0f, 1.5f, -3.0f));
  for (glm::mat4& m : model) m = shift * m;
  const glm::vec3 after = centre_of_mass(s, model, 60.0f).position;
  EXPECT_NEAR(after.x - before.x, 2.0f, 1e-5f);
  EXPECT_NEAR(after.y - before.y, 1.5f, 1e-5f);
  EXPECT_NEAR(after.z - before.z, -3.0f, 1e-5f);
}

// Only the foot's point (midway between ankle and toe) depends on the toe joint, so
// moving the toe by d moves the centre of mass by the foot's share of d / 2.
TEST(CentreOfMass, OneSegmentMovesItByItsShare) {
  const Skeleton s;
  std::vector<glm::mat4> model = bind_model(s);
  const glm::vec3 before = centre_of_mass(s, model, 70.0f).position;
  const glm::vec3 d(0.0f, 0.3f, 0.4f);
  model[joint::left_toe][3] += glm::vec4(d, 0.0f);
  const glm::vec3 after = centre_of_mass(s, model, 70.0f).position;
  float foot = 0.0f;
  for (const BodySegment& seg : body_segments()) {
    if (seg.name == "left_foot") foot = seg.mass_fraction;
  }
  const glm::vec3 expected = foot * 0.5f * d;
  EXPECT_NEAR(after.x - before.x, expected.x, 1e-6f);
  EXPECT_NEAR(after.y - before.y, expected.y, 1e-6f);
  EXPECT_NEAR(after.z - before.z, expected.z, 1e-6f);
}

TEST(CentreOfMass, APropAddsItsWeightedPosition) {
  const Skeleton s;
  const std::vector<glm::mat4> model = bind_model(s);
  const glm::vec3 body = centre_of_mass(s, model, 60.0f).position;
  const glm::vec3 prop(0.0f, 1.4f, 0.5f);
  const CentreOfMass c = centre_of_mass(s, model, 60.0f, 3.0f, prop);
  const glm::vec3 expected = (body * 60.0f + prop * 3.0f) / 63.0f;
  EXPECT_FLOAT_EQ(c.mass, 63.0f);
  EXPECT_NEAR(glm::length(c.position - expected), 0.0f, 1e-5f);
}

// Within the 64-gon's sagitta (r (1 - cos(pi/64)) = 0.18 mm at r = 0.15 m) of the exact hull.
constexpr float kPolygon = 0.15f * (1.0f - 0.998795456f) + 1e-5f;

TEST(SupportDistance, OneDisc) {
  const std::array<SupportDisc, 1> disc{{{glm::vec2(1.0f, 2.0f), 0.15f}}};
  EXPECT_NEAR(support_distance({1.0f, 2.0f}, disc), -0.15f, kPolygon);
  EXPECT_NEAR(support_distance({2.0f, 2.0f}, disc), 0.85f, kPolygon);
  EXPECT_NEAR(support_distance({1.0f, 2.1f}, disc), -0.05f, kPolygon);
  EXPECT_NEAR(support_distance({1.3f, 2.4f}, disc), 0.5f - 0.15f, kPolygon);
}

TEST(SupportDistance, TheHullOfTwoDiscsBridgesTheGap) {
  const std::array<SupportDisc, 2> discs{{{glm::vec2(0.0f, 0.0f), 0.15f}, {glm::vec2(1.0f, 0.0f), 0.15f}}};
  EXPECT_NEAR(support_distance({0.5f, 0.0f}, discs), -0.15f, kPolygon) << "between the poles, over the gap";
  EXPECT_NEAR(support_distance({0.5f, 0.5f}, discs), 0.35f, kPolygon);
  EXPECT_NEAR(support_distance({-0.5f, 0.0f}, discs), 0.35f, kPolygon);
  EXPECT_NEAR(support_distance({0.5f, 0.149f}, discs), -0.001f, kPolygon);
}

TEST(SupportDistance, UnequalDiscsAndNone) {
  const std::array<SupportDisc, 2> discs{{{glm::vec2(0.0f, 0.0f), 0.1f}, {glm::vec2(1.0f, 0.0f), 0.3f}}};
  // The hull's edge is tangent to both circles: at the midpoint it is 0.2 m from the axis
  // (the tangent line's distance there, for a gap this long, to within a few mm).
  EXPECT_LT(support_distance({0.5f, 0.18f}, discs), 0.0f);
  EXPECT_GT(support_distance({0.5f, 0.23f}, discs), 0.0f);
  EXPECT_TRUE(std::isinf(support_distance({0.0f, 0.0f}, {})));
}

// The demo stands balanced: wherever both feet rest on poles and the pelvis is still,
// the centre of mass (the body of 65 kg and the lion head of 2.5 kg, ours) lies over the
// hull of the two pole tops.
TEST(Balance, TheDemoStandsOverItsPoles) {
  const Performance demo = make_demo_performance();
  const Skeleton skeleton;
  PoseSample pose, later;
  int checked = 0;
  float worst = -1.0f;
  double worst_t = 0.0;
  const double dt = 1.0 / demo.fps;
  const double end = demo.timeline.duration();
  for (double t = 0.0; t + dt <= end; t += dt) {
    ASSERT_TRUE(sample_pose(demo, skeleton, t, pose));
    ASSERT_TRUE(sample_pose(demo, skeleton, t + dt, later));
    if (pose.planted[0] < 0 || pose.planted[1] < 0) continue;
    const glm::vec3 pelvis(pose.model[joint::pelvis][3]), next(later.model[joint::pelvis][3]);
    if (glm::length(next - pelvis) > 1e-4f) continue;  // moving: not a held pose
    std::vector<SupportDisc> discs;
    for (int pole : pose.planted) {
      const Pole* p = demo.find_pole(pole);
      ASSERT_NE(p, nullptr);
      discs.push_back({p->ground, p->radius});
    }
    const CentreOfMass c = centre_of_mass(skeleton, pose.model, 65.0f, 2.5f, pose.lion_head.translation);
    const float d = support_distance({c.position.x, c.position.z}, discs);
    if (d > worst) {
      worst = d;
      worst_t = t;
    }
    ++checked;
  }
  std::printf("held two-pole poses checked: %d; the centre of mass at most %.3f m from the support's edge (%s, t %.2f s)\n",
              checked, std::fabs(worst), worst <= 0.0f ? "inside" : "outside", worst_t);
  EXPECT_GT(checked, 30);
  EXPECT_LE(worst, 0.0f) << "at " << worst_t << " s the centre of mass is " << worst << " m outside the poles";
}

}  // namespace
}  // namespace meihua
