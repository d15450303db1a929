// meihua core: projectile jumps between poles (docs/design.md §6).
//
// The centre of mass (the pelvis joint, ours) flies as a projectile from the take-off
// point to the landing point. R is the horizontal distance between those two points and
// the rise dh is landing height minus take-off height (metres); V0 the launch speed
// (m/s), g gravity (m/s², along -Y). The launch angle theta comes from
//   tan theta = (V0² ± sqrt(V0⁴ - g (g R² + 2 dh V0²))) / (g R)
// (minus: the low arc, plus: the high arc), which for dh = 0 is R = V0² sin 2θ / g.
// Flight time T = R / (V0 cos θ); apex above the take-off point H = V0² sin² θ / (2g)
// (0 when θ <= 0: the arc only falls). With R = 0 the jump is vertical (θ = 90°) and T
// is the time to come down to dh (high) or to pass dh on the way up (low).
// No real θ when the root is imaginary; the least speed that reaches is
//   V0² = g (dh + sqrt(R² + dh²))   (= g R for dh = 0).
#pragma once

#include <string>
#include <string_view>

namespace meihua {

// One arc of a solved jump. Times in seconds from take-off, angles in radians.
struct JumpArc {
  double theta = 0.0;        // launch angle above the horizontal, radians
  double apex = 0.0;         // height of the apex above the take-off point, metres (>= 0)
  double apex_time = 0.0;    // time of the apex from take-off, s (0 when theta <= 0)
  double flight_time = 0.0;  // take-off to landing, s (> 0)
  double vx = 0.0, vy = 0.0; // launch velocity: horizontal (towards landing) and vertical, m/s
};

struct JumpSolution {
  bool reachable = false;
  JumpArc low, high;         // both roots (equal when V0 is exactly the least speed)
  double least_v0 = 0.0;     // the least launch speed that reaches, m/s (always set)
};

// The least launch speed that reaches (R, dh) under g: sqrt(g (dh + sqrt(R² + dh²))).
double least_launch_speed(double distance, double rise, double g);

struct JumpJob {
  double distance = 0.0;  // R, metres, >= 0
  double rise = 0.0;      // dh, metres (landing minus take-off height)
  double v0 = 4.5;        // launch speed, m/s, > 0
  double g = 9.81;        // m/s², > 0
  JumpSolution* solution = nullptr;  // output, caller-owned

  // Finite inputs, distance >= 0, v0 > 0, g > 0, an output, and not (R = 0, dh = 0, ...)
  // degenerate beyond what the formulas handle.
  bool validate() const;
  // Solves both arcs. Returns false when validate() fails (nothing written) or when no
  // arc reaches (solution->reachable = false, least_v0 set).
  bool run() const;
};

// The one-line message of an unreachable jump, e.g. "jump from pole 3 to pole 7
// (distance 3.00 m, rise 0.00 m) is out of reach at v0 4.00 m/s: least v0 5.42 m/s";
// `from` / `to` describe the take-off and landing poles ("pole 3", "poles 3 and 4").
std::string unreachable_jump_message(std::string_view from, std::string_view to, double distance, double rise,
                                     double v0, double g);
// The same with single poles: "jump from pole 3 to pole 7 ...".
std::string unreachable_jump_message(int from_pole, int to_pole, double distance, double rise, double v0, double g);

}  // namespace meihua
