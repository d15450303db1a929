#include "core/anim/easing.h"

#include <algorithm>
#include <cmath>

namespace meihua {
namespace {

// x(s) = ((ax s + bx) s + cx) s for control abscissae 0, x1, x2, 1 (power basis).
struct Cubic {
  double a, b, c;
  double value(double s) const { return ((a * s + b) * s + c) * s; }
  double slope(double s) const { return (3.0 * a * s + 2.0 * b) * s + c; }
};

Cubic power_basis(double p1, double p2) {
  return {1.0 + 3.0 * p1 - 3.0 * p2, 3.0 * p2 - 6.0 * p1, 3.0 * p1};
}

// Double-double helpers (error-free transformations), for the one residual that needs
// more than double precision: see solve_near_inflection().
struct DD {
  double hi, lo;
};
DD two_sum(double a, double b) {
  const double s = a + b;
  const double bb = s - a;
  return {s, (a - (s - bb)) + (b - bb)};
}
DD two_prod(double a, double b) {
  const double p = a * b;
  return {p, std::fma(a, b, -p)};
}
DD dd_mul(DD a, double b) {
  DD p = two_prod(a.hi, b);
  p.lo += a.lo * b;
  return two_sum(p.hi, p.lo);
}
DD dd_add(DD a, DD b) {
  DD s = two_sum(a.hi, b.hi);
  s.lo += a.lo + b.lo;
  return two_sum(s.hi, s.lo);
}

// Newton's method (in Halley's third-order form, which saves about one iteration of
// the four typical here) with a bisection fallback, on x(s) = u over the bracket
// [0, 1]. Well conditioned whenever x'(s) is not tiny in the interior; it may vanish at
// s = 0 or 1, where x(s) is evaluated to full relative precision, so the root still is.
double solve_bracketed(const Cubic& x, double u) {
  double lo = 0.0, hi = 1.0;
  double s = u;
  for (int i = 0; i < 64; ++i) {
    const double f = x.value(s) - u;
    if (f == 0.0) return s;
    if (f < 0.0) {
      lo = s;
    } else {
      hi = s;
    }
    const double d1 = x.slope(s);
    const double d2 = 6.0 * x.a * s + 2.0 * x.b;
    double next = s - 2.0 * f * d1 / (2.0 * d1 * d1 - f * d2);
    // Left the bracket (or a zero/NaN denominator): bisect instead.
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    // A step this small leaves an error far below it (third-order convergence), and a
    // bisection step this small means the bracket is that narrow: either way y is
    // within ~1e-9 of the curve. Relative to the distance from the nearer end, because
    // where x'(s) vanishes at an end the steps from a start at u grow only geometrically
    // (x = s^3 from u = 6e-11: 6e-11, 1.2e-10, ... up to the root 4e-4).
    // (next is inside the bracket, never NaN: a comparison does what std::fmin would,
    // without its library call.)
    const double from_end = next < 1.0 - next ? next : 1.0 - next;
    if (std::fabs(next - s) < 1e-10 * from_end) return next;
    s = next;
  }
  return s;
}

// Steep handles (x1 -> 1, x2 -> 0, e.g. h1 = h2 = 1) make x'(s) vanish at the
// inflection s0 inside (0, 1): x(s) - u has a (near) triple root there, and its value
// in double (error ~1e-16) fixes s only to ~cbrt(1e-16/4) ~ 3e-6, which is 4.5e-6 in
// y. Around s0 the cubic is c0 + c1 t + c2 t^2 + c3 t^3 (t = s - s0, c2 ~ 0), so only
// c0 = x(s0) - u needs extra precision: it is evaluated in double-double, the rest is
// Cardano's formula for the (one) real root, polished by Newton.
double solve_near_inflection(double p1, double p2, double u, double s0) {
  // Exact power-basis coefficients as double-double (products by 3 and 6 are error-free
  // transformations, so any double abscissae are represented exactly).
  const DD c = two_prod(3.0, p1);
  const DD b = dd_add(two_prod(3.0, p2), two_prod(-6.0, p1));
  const DD a = dd_add(dd_add({1.0, 0.0}, c), two_prod(-3.0, p2));
  DD r = dd_add(dd_mul(a, s0), b);
  r = dd_add(dd_mul(r, s0), c);
  r = dd_mul(r, s0);
  const DD q0 = dd_add(r, {-u, 0.0});
  const double c0 = q0.hi + q0.lo;
  const double c3 = a.hi + a.lo;
  const double c2 = (b.hi + 3.0 * c3 * s0) + b.lo;
  const double c1 = c.hi + s0 * (2.0 * (b.hi + b.lo) + 3.0 * c3 * s0);

  const double lo = -s0, hi = 1.0 - s0;
  // Depressed cubic c3 t^3 + c1 t + c0 = 0 with c1 >= 0: one real root.
  const double P = std::max(c1, 0.0) / (3.0 * c3);
  const double Q = c0 / (2.0 * c3);
  const double A = -std::copysign(std::cbrt(std::fabs(Q) + std::sqrt(Q * Q + P * P * P)), Q);
  double t = A != 0.0 ? A - P / A : 0.0;
  t = std::clamp(t, lo, hi);
  for (int i = 0; i < 4; ++i) {
    const double g = ((c3 * t + c2) * t + c1) * t + c0;
    const double dg = (3.0 * c3 * t + 2.0 * c2) * t + c1;
    if (g == 0.0 || !(dg > 0.0)) break;
    const double next = std::clamp(t - g / dg, lo, hi);
    const bool done = std::fabs(next - t) <= 1e-16 * std::fabs(t);
    t = next;
    if (done) break;
  }
  return s0 + t;
}

// The time parameter s in [0, 1] with x(s) = u, for clamped abscissae p1, p2.
double solve_s(double p1, double p2, double u) {
  const Cubic x = power_basis(p1, p2);
  // x'(s) can only get small inside (0, 1) when x1 is near 1 and x2 near 0.
  if (p1 > 0.75 && p2 < 0.25) {
    const double s0 = (2.0 * p1 - p2) / x.a;  // x''(s0) = 0
    if (s0 > 0.0 && s0 < 1.0 && x.slope(s0) < 1e-3) return solve_near_inflection(p1, p2, u, s0);
  }
  return solve_bracketed(x, u);
}

}  // namespace

bool Ease::valid() const {
  return std::isfinite(x1) && std::isfinite(y1) && std::isfinite(x2) && std::isfinite(y2) && x1 >= 0.0f &&
         x1 <= 1.0f && x2 >= 0.0f && x2 <= 1.0f;
}

double ease_curve(double x1, double y1, double x2, double y2, double u) {
  // Written so NaN goes to 0 as well.
  if (!(u > 0.0)) return 0.0;
  if (!(u < 1.0)) return 1.0;
  // A NaN abscissa goes to 0, so the bracket stays [0, 1]. (Comparisons, not
  // std::fmin/fmax: those are library calls here.)
  auto unit = [](double x) { return x > 0.0 ? (x < 1.0 ? x : 1.0) : 0.0; };
  const double p1 = unit(x1);
  const double p2 = unit(x2);
  // Control points on the diagonal: y(s) = x(s) for every s, so y = u exactly.
  if (p1 == y1 && p2 == y2) return u;
  const double s = solve_s(p1, p2, u);
  return power_basis(y1, y2).value(s);
}

double ease(const Ease& e, double u) { return ease_curve(e.x1, e.y1, e.x2, e.y2, u); }

float ease(const Ease& e, float u) { return static_cast<float>(ease(e, static_cast<double>(u))); }

std::array<glm::vec2, 4> ease_control_points(const Ease& e, const EaseInterval& in) {
  const float dt = in.t1 - in.t0, dv = in.v1 - in.v0;
  return {glm::vec2(in.t0, in.v0), glm::vec2(in.t0 + e.x1 * dt, in.v0 + e.y1 * dv),
          glm::vec2(in.t0 + e.x2 * dt, in.v0 + e.y2 * dv), glm::vec2(in.t1, in.v1)};
}

Ease ease_from_control_points(glm::vec2 p1, glm::vec2 p2, const EaseInterval& in, const Ease& keep) {
  Ease e = keep;
  const float dt = in.t1 - in.t0, dv = in.v1 - in.v0;
  if (dt != 0.0f && std::isfinite(dt)) {
    e.x1 = std::fmin(std::fmax((p1.x - in.t0) / dt, 0.0f), 1.0f);
    e.x2 = std::fmin(std::fmax((p2.x - in.t0) / dt, 0.0f), 1.0f);
  }
  if (dv != 0.0f && std::isfinite(dv)) {
    e.y1 = (p1.y - in.v0) / dv;
    e.y2 = (p2.y - in.v0) / dv;
  }
  return e;
}

float ease_value(const Ease& e, const EaseInterval& in, float t) {
  const float dt = in.t1 - in.t0;
  // A zero-length interval jumps to its end value.
  const float u = dt > 0.0f ? (t - in.t0) / dt : (t < in.t0 ? 0.0f : 1.0f);
  return in.v0 + (in.v1 - in.v0) * ease(e, u);
}

}  // namespace meihua
