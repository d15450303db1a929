#include "core/anim/easing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

namespace meihua {
namespace {

// Independent reference: bisection on the Bernstein form in quad precision (113-bit
// mantissa), so even at the triple root of h1 = h2 = 1 the residual's rounding moves s
// by only ~cbrt(1e-34) ~ 5e-12.
__extension__ typedef __float128 Quad;

Quad bernstein(Quad p1, Quad p2, Quad s) {
  const Quad t = 1 - s;
  return 3 * t * t * s * p1 + 3 * t * s * s * p2 + s * s * s;
}

double reference_curve(double x1, double y1, double x2, double y2, double u) {
  if (u <= 0.0) return 0.0;
  if (u >= 1.0) return 1.0;
  Quad lo = 0, hi = 1;
  const Quad qu = u;
  for (int i = 0; i < 60; ++i) {  // 2^-60 ~ 1e-18, far below 1e-15
    const Quad mid = (lo + hi) / 2;
    if (bernstein(x1, x2, mid) < qu) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return static_cast<double>(bernstein(y1, y2, (lo + hi) / 2));
}

double reference_ease(const Ease& e, double u) { return reference_curve(e.x1, e.y1, e.x2, e.y2, u); }

// Dense u grid: uniform steps plus geometric runs into both ends, plus the floats
// right next to 0.5 (the steep point of h1 = h2 = 1).
std::vector<float> u_grid() {
  std::vector<float> us;
  for (int i = 0; i <= 2000; ++i) us.push_back(static_cast<float>(i) / 2000.0f);
  for (float d = 1e-2f; d > 1e-9f; d *= 0.5f) {
    us.push_back(d);
    us.push_back(1.0f - d);
    us.push_back(0.5f + d);
    us.push_back(0.5f - d);
  }
  float a = 0.5f, b = 0.5f;
  for (int i = 0; i < 64; ++i) {
    a = std::nextafter(a, 0.0f);
    b = std::nextafter(b, 1.0f);
    us.push_back(a);
    us.push_back(b);
  }
  us.push_back(std::nextafter(1.0f, 0.0f));
  us.push_back(std::numeric_limits<float>::denorm_min());
  return us;
}

std::vector<Ease> handle_pairs() {
  std::vector<Ease> eases;
  const float fixed[] = {0.0f, 1.0f, 0.42f, 0.5f, 0.999f, 1e-6f, 0.999999f};
  for (float h1 : fixed) {
    for (float h2 : fixed) eases.push_back(Ease::handles(h1, h2));
  }
  // Nearly steep: x'(s) tiny but not zero inside (0, 1).
  eases.push_back(Ease::handles(1.0f, 1.0f - 1e-30f));
  eases.push_back({1.0f, 0.0f, 1e-30f, 1.0f});
  eases.push_back({1.0f, 0.0f, 1e-7f, 1.0f});
  eases.push_back({0.9999f, 0.0f, 2e-5f, 1.0f});
  // x(s0) within ~1e-16 of u = 0.5 but not equal: plain double Newton/bisection is off by
  // up to 3e-6 in y here (the residual's rounding hides a near triple root).
  for (float x2 : {1e-14f, 1e-15f, 1e-16f, 1e-17f, 1e-18f, 1e-20f}) {
    eases.push_back({1.0f, 0.0f, x2, 1.0f});
    eases.push_back({1.0f, 0.2f, x2, 0.7f});
  }
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> h(0.0f, 1.0f);
  for (int i = 0; i < 40; ++i) eases.push_back(Ease::handles(h(rng), h(rng)));
  // Free handles (ours): y not pinned, even outside [0, 1].
  std::uniform_real_distribution<float> y(-1.0f, 2.0f);
  for (int i = 0; i < 20; ++i) eases.push_back({h(rng), y(rng), h(rng), y(rng)});
  eases.push_back({0.0f, 1.0f, 1.0f, 0.0f});  // vertical tangents at both ends
  return eases;
}

TEST(Easing, Validity) {
  EXPECT_TRUE(Ease::linear().valid());
  EXPECT_TRUE(Ease::handles(1.0f, 1.0f).valid());
  EXPECT_TRUE((Ease{0.3f, -2.0f, 0.7f, 3.0f}.valid()));  // free y may leave [0, 1]
  EXPECT_FALSE((Ease{-0.01f, 0.0f, 0.5f, 1.0f}.valid()));
  EXPECT_FALSE((Ease{0.5f, 0.0f, 1.01f, 1.0f}.valid()));
  EXPECT_FALSE((Ease{std::nanf(""), 0.0f, 0.5f, 1.0f}.valid()));
  EXPECT_FALSE((Ease{0.5f, std::numeric_limits<float>::infinity(), 0.5f, 1.0f}.valid()));
  EXPECT_FALSE((Ease{0.5f, 0.0f, 0.5f, std::nanf("")}.valid()));
}

TEST(Easing, PresetsAreTheCssCurves) {
  EXPECT_EQ(Ease::handles(0.3f, 0.2f).x1, 0.3f);
  EXPECT_FLOAT_EQ(Ease::handles(0.3f, 0.2f).x2, 0.8f);
  EXPECT_EQ(Ease::handles(0.3f, 0.2f).y1, 0.0f);
  EXPECT_EQ(Ease::handles(0.3f, 0.2f).y2, 1.0f);
  EXPECT_FLOAT_EQ(Ease::handles(0.3f, 0.2f).h2(), 0.2f);
  // CSS ease-in (0.42, 0, 1, 1) is slow then fast; ease-out the mirror image.
  for (float u : {0.1f, 0.25f, 0.5f, 0.75f, 0.9f}) {
    EXPECT_LT(ease(Ease::ease_in(), u), u);
    EXPECT_GT(ease(Ease::ease_out(), u), u);
    EXPECT_NEAR(ease(Ease::ease_in(), u), 1.0f - ease(Ease::ease_out(), 1.0f - u), 1e-6f);
    EXPECT_NEAR(ease(Ease::linear(), u), u, 1e-6f);
  }
  EXPECT_NEAR(ease(Ease::ease_in_out(), 0.5f), 0.5f, 1e-7f);
}

TEST(Easing, ExactEndsAndClampedInput) {
  for (const Ease& e : handle_pairs()) {
    EXPECT_EQ(ease(e, 0.0f), 0.0f);
    EXPECT_EQ(ease(e, 1.0f), 1.0f);
    EXPECT_EQ(ease(e, -3.0f), 0.0f);
    EXPECT_EQ(ease(e, 7.0f), 1.0f);
    EXPECT_EQ(ease(e, std::nanf("")), 0.0f);
    EXPECT_EQ(ease(e, -std::numeric_limits<float>::infinity()), 0.0f);
    EXPECT_EQ(ease(e, std::numeric_limits<float>::infinity()), 1.0f);
  }
}

TEST(Easing, MatchesQuadPrecisionReferenceEverywhere) {
  const std::vector<float> us = u_grid();
  double worst = 0.0;
  for (const Ease& e : handle_pairs()) {
    ASSERT_TRUE(e.valid());
    for (float u : us) {
      const float got = ease(e, u);
      ASSERT_TRUE(std::isfinite(got)) << "u " << u << " x1 " << e.x1 << " x2 " << e.x2;
      const double want = reference_ease(e, static_cast<double>(u));
      const double err = std::fabs(static_cast<double>(got) - want);
      worst = std::max(worst, err);
      ASSERT_LE(err, 1e-6) << "u " << u << " x1 " << e.x1 << " y1 " << e.y1 << " x2 " << e.x2 << " y2 "
                           << e.y2 << " got " << got << " want " << want;
    }
  }
  // The float result itself is the only rounding left.
  EXPECT_LE(worst, 2.5e-7);
}

// The double form keeps the precision the float form rounds away: at u = 0.5005 on the
// steep curve dy/du is ~50, so rounding u to a float alone moves y by ~1e-6.
TEST(Easing, DoubleFormMatchesQuadPrecisionReferenceAtDoubleTimes) {
  std::vector<double> us;
  for (int i = 0; i <= 2000; ++i) us.push_back(static_cast<double>(i) / 2000.0);
  for (double d = 1e-2; d > 1e-15; d *= 0.37) {
    for (double c : {0.0, 0.5, 1.0}) {
      us.push_back(c + d);
      us.push_back(c - d);
    }
  }
  double worst = 0.0;
  for (const Ease& e : handle_pairs()) {
    for (double u : us) {
      const double got = ease(e, u);
      const double want = reference_ease(e, u);
      worst = std::max(worst, std::fabs(got - want));
      ASSERT_LE(std::fabs(got - want), 1e-8) << "u " << u << " x1 " << e.x1 << " x2 " << e.x2 << " got " << got;
    }
  }
  EXPECT_LE(worst, 1e-9);
  // Handles that are not floats (0.1, 0.7 as doubles): the curve is the double one.
  for (double u : us) {
    const double want = reference_curve(0.1, 0.0, 0.3, 1.0, u);
    ASSERT_LE(std::fabs(ease_curve(0.1, 0.0, 0.3, 1.0, u) - want), 1e-9) << u;
  }
  // The command line's figure: 2000 intervals of cubic-bezier(1, 0, 0, 1).
  for (int i = 0; i <= 2000; ++i) {
    const double u = static_cast<double>(i) / 2000.0;
    ASSERT_LE(std::fabs(ease_curve(1.0, 0.0, 0.0, 1.0, u) - reference_curve(1.0, 0.0, 0.0, 1.0, u)), 1e-9) << u;
  }
}

TEST(Easing, SteepHandlesAtTheTripleRoot) {
  // h1 = h2 = 1: x(s) = 1/2 + 4 (s - 1/2)^3, y(s) = 1/2 + 3/2 (s - 1/2) - 2 (s - 1/2)^3.
  const Ease steep = Ease::handles(1.0f, 1.0f);
  for (float u : {0.5f, std::nextafter(0.5f, 1.0f), std::nextafter(0.5f, 0.0f), 0.5f + 1e-6f, 0.25f, 0.9f}) {
    const double t = std::cbrt((static_cast<double>(u) - 0.5) / 4.0);
    const double want = 0.5 + 1.5 * t - 2.0 * t * t * t;
    EXPECT_NEAR(ease(steep, u), want, 1e-7) << u;
  }
  EXPECT_EQ(ease(steep, 0.5f), 0.5f);
}

TEST(Easing, MonotonicForPinnedHandles) {
  const std::vector<float> fixed = {0.0f, 1.0f, 0.42f, 0.999999f, 1e-6f};
  std::vector<Ease> eases;
  for (float a : fixed) {
    for (float b : fixed) eases.push_back(Ease::handles(a, b));
  }
  std::mt19937 rng(99);
  std::uniform_real_distribution<float> h(0.0f, 1.0f);
  for (int i = 0; i < 20; ++i) eases.push_back(Ease::handles(h(rng), h(rng)));
  for (const Ease& e : eases) {
    float prev = 0.0f;
    for (int i = 0; i <= 20000; ++i) {
      const float v = ease(e, static_cast<float>(i) / 20000.0f);
      ASSERT_GE(v, prev) << "h1 " << e.h1() << " h2 " << e.h2() << " at " << i;
      prev = v;
    }
    // Every float next to the steep middle, too.
    float u = 0.49f;
    prev = ease(e, u);
    for (int i = 0; i < 4000; ++i) {
      u = std::nextafter(u, 1.0f);
      const float v = ease(e, u);
      ASSERT_GE(v, prev) << "h1 " << e.h1() << " h2 " << e.h2() << " at u " << u;
      prev = v;
    }
  }
}

TEST(Easing, InvalidAbscissaeStayFinite) {
  // Out-of-range x is clamped to [0, 1], so the curve stays a function of u.
  const Ease wild{-5.0f, 0.0f, 9.0f, 1.0f};
  const Ease nan_x{std::nanf(""), 0.0f, 0.5f, 1.0f};
  for (int i = 0; i <= 100; ++i) {
    const float u = static_cast<float>(i) / 100.0f;
    EXPECT_TRUE(std::isfinite(ease(wild, u)));
    EXPECT_TRUE(std::isfinite(ease(nan_x, u)));
    EXPECT_EQ(ease(wild, u), ease(Ease{0.0f, 0.0f, 1.0f, 1.0f}, u));
  }
}

TEST(Easing, ControlPointsScaleWithTheInterval) {
  const Ease e{0.3f, 0.1f, 0.8f, 1.2f};
  const EaseInterval a{1.0f, 2.0f, 10.0f, 20.0f};
  const EaseInterval b{1.0f, 4.5f, 10.0f, 20.0f};  // the second key moved later
  const auto pa = ease_control_points(e, a);
  const auto pb = ease_control_points(e, b);
  EXPECT_EQ(pa[0], glm::vec2(1.0f, 10.0f));
  EXPECT_EQ(pa[3], glm::vec2(2.0f, 20.0f));
  EXPECT_EQ(pb[3], glm::vec2(4.5f, 20.0f));
  EXPECT_FLOAT_EQ(pa[1].x, 1.3f);
  EXPECT_FLOAT_EQ(pa[1].y, 11.0f);
  EXPECT_FLOAT_EQ(pa[2].x, 1.8f);
  EXPECT_FLOAT_EQ(pa[2].y, 22.0f);
  // Handles scale along time: the same fraction of the new interval, same values.
  for (int i : {1, 2}) {
    EXPECT_NEAR((pb[i].x - b.t0) / (b.t1 - b.t0), (pa[i].x - a.t0) / (a.t1 - a.t0), 1e-6f);
    EXPECT_FLOAT_EQ(pb[i].y, pa[i].y);
  }
  // The shape is kept: the value at the same fraction u is unchanged.
  for (int i = 0; i <= 50; ++i) {
    const float u = static_cast<float>(i) / 50.0f;
    EXPECT_NEAR(ease_value(e, a, a.t0 + u * (a.t1 - a.t0)), ease_value(e, b, b.t0 + u * (b.t1 - b.t0)), 2e-5f);
    EXPECT_NEAR(ease_value(e, a, a.t0 + u * (a.t1 - a.t0)), 10.0f + 10.0f * ease(e, u), 2e-5f);
  }
  // And back: the editor's absolute points give the same Ease.
  const Ease back = ease_from_control_points(pb[1], pb[2], b);
  EXPECT_NEAR(back.x1, e.x1, 1e-6f);
  EXPECT_NEAR(back.y1, e.y1, 1e-6f);
  EXPECT_NEAR(back.x2, e.x2, 1e-6f);
  EXPECT_NEAR(back.y2, e.y2, 1e-6f);
  // Dragging a handle past its key clamps it to the interval.
  const Ease dragged = ease_from_control_points({0.0f, 10.0f}, {9.0f, 20.0f}, a);
  EXPECT_EQ(dragged.x1, 0.0f);
  EXPECT_EQ(dragged.x2, 1.0f);
  EXPECT_TRUE(dragged.valid());
  // A flat interval has no value scale: y is kept from `keep`.
  const EaseInterval flat{0.0f, 1.0f, 5.0f, 5.0f};
  const Ease kept = ease_from_control_points({0.25f, 5.0f}, {0.5f, 5.0f}, flat, e);
  EXPECT_EQ(kept.y1, e.y1);
  EXPECT_EQ(kept.y2, e.y2);
  EXPECT_FLOAT_EQ(kept.x1, 0.25f);
  // Outside the interval the value holds at the keys.
  EXPECT_EQ(ease_value(e, a, 0.0f), 10.0f);
  EXPECT_EQ(ease_value(e, a, 3.0f), 20.0f);
}

}  // namespace
}  // namespace meihua
