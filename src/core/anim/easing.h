// meihua core: cubic Bezier easing between two keys (docs/design.md §4).
//
// The timing curve of one key interval is B(s) with P0 = (0,0), P1 = (x1,y1),
// P2 = (x2,y2), P3 = (1,1); x is the time fraction u in [0,1], y the eased fraction.
// The method pins the tangent ends (y1 = 0, y2 = 1) and writes the handles as h1 = x1,
// h2 = 1 - x2: that is CSS cubic-bezier(h1, 0, 1-h2, 1). Free handles (ours) let y1/y2
// move too. Handles are fractions of the key interval, so retiming a key scales the
// control points along the time axis and the curve keeps its shape.
#pragma once

#include <glm/vec2.hpp>

#include <array>

namespace meihua {

struct Ease {
  float x1 = 0.0f, y1 = 0.0f;  // first control point; x in [0,1]
  float x2 = 1.0f, y2 = 1.0f;  // second control point; x in [0,1]
  // Default: linear.

  // The pinned form (docs/design.md §4.1): P1 = (h1, 0), P2 = (1 - h2, 1).
  static Ease handles(float h1, float h2) { return {h1, 0.0f, 1.0f - h2, 1.0f}; }
  static Ease linear() { return {}; }
  static Ease ease_in() { return handles(0.42f, 0.0f); }     // slow -> fast (CSS ease-in)
  static Ease ease_out() { return handles(0.0f, 0.42f); }    // fast -> slow (CSS ease-out)
  static Ease ease_in_out() { return handles(0.42f, 0.42f); }

  float h1() const { return x1; }
  float h2() const { return 1.0f - x2; }
  bool valid() const;  // finite, x1 and x2 in [0,1]
};

// Eased fraction at time fraction u (clamped to [0,1]; NaN counts as 0): y(s) where
// x(s) = u, in double throughout (docs/design.md §4.3). Within 1e-9 of the exact curve
// for every double u, steep handles included; exact at u = 0 and 1.
double ease_curve(double x1, double y1, double x2, double y2, double u);
// The same for `e` (abscissae clamped to [0,1]).
double ease(const Ease& e, double u);
// The float form (what float tracks and the curve editor use): the double result rounded.
float ease(const Ease& e, float u);

// One key interval as the curve editor draws it: time t0 -> t1 (seconds), value v0 -> v1.
struct EaseInterval {
  float t0 = 0.0f, t1 = 1.0f;  // key times, seconds; t1 > t0 for a usable interval
  float v0 = 0.0f, v1 = 1.0f;  // key values (any unit)
};
// Absolute control points P0..P3 as (time, value) of `e` drawn on `interval`.
std::array<glm::vec2, 4> ease_control_points(const Ease& e, const EaseInterval& interval);
// Inverse of ease_control_points: the Ease whose inner points on `interval` are p1, p2 (x clamped to [0,1]); a flat (v0 == v1) or zero-length interval keeps `keep`'s y resp. x.
Ease ease_from_control_points(glm::vec2 p1, glm::vec2 p2, const EaseInterval& interval, const Ease& keep = {});
// Value at absolute time t (clamped to the interval): v0 + (v1 - v0) * ease(e, (t - t0) / (t1 - t0)).
float ease_value(const Ease& e, const EaseInterval& interval, float t);

}  // namespace meihua
