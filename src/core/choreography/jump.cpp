#include "core/choreography/jump.h"

#include <cmath>
#include <cstdio>

namespace meihua {
namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kTinyDistance = 1e-9;  // metres: below this a jump is vertical

JumpArc make_arc(double theta, double v0, double flight_time, double g) {
  JumpArc arc;
  arc.theta = theta;
  arc.vx = v0 * std::cos(theta);
  arc.vy = v0 * std::sin(theta);
  arc.flight_time = flight_time;
  if (arc.vy > 0.0) {
    arc.apex = arc.vy * arc.vy / (2.0 * g);
    arc.apex_time = arc.vy / g;
  }
  return arc;
}

}  // namespace

double least_launch_speed(double distance, double rise, double g) {
  return std::sqrt(std::max(0.0, g * (rise + std::sqrt(distance * distance + rise * rise))));
}

bool JumpJob::validate() const {
  return solution != nullptr && std::isfinite(distance) && std::isfinite(rise) && std::isfinite(v0) &&
         std::isfinite(g) && distance >= 0.0 && v0 > 0.0 && g > 0.0;
}

bool JumpJob::run() const {
  if (!validate()) return false;
  JumpSolution out;
  out.least_v0 = least_launch_speed(distance, rise, g);
  const double v2 = v0 * v0;
  if (distance < kTinyDistance) {
    // Straight up: the landing height must lie below the apex.
    const double disc = v2 - 2.0 * g * rise;
    if (disc < 0.0) {
      *solution = out;
      return false;
    }
    const double root = std::sqrt(disc);
    out.high = make_arc(kHalfPi, v0, (v0 + root) / g, g);
    // Passing dh on the way up only counts when it lies above the take-off point.
    out.low = rise > 0.0 ? make_arc(kHalfPi, v0, (v0 - root) / g, g) : out.high;
    out.reachable = true;
    *solution = out;
    return true;
  }
  const double disc = v2 * v2 - g * (g * distance * distance + 2.0 * rise * v2);
  if (disc < 0.0) {
    *solution = out;
    return false;
  }
  const double root = std::sqrt(disc);
  const double theta_low = std::atan((v2 - root) / (g * distance));
  const double theta_high = std::atan((v2 + root) / (g * distance));
  out.low = make_arc(theta_low, v0, distance / (v0 * std::cos(theta_low)), g);
  out.high = make_arc(theta_high, v0, distance / (v0 * std::cos(theta_high)), g);
  out.reachable = true;
  *solution = out;
  return true;
}

std::string unreachable_jump_message(std::string_view from, std::string_view to, double distance, double rise,
                                     double v0, double g) {
  char buf[200];
  std::snprintf(buf, sizeof buf, " (distance %.2f m, rise %.2f m) is out of reach at v0 %.2f m/s: least v0 %.2f m/s",
                distance, rise, v0, least_launch_speed(distance, rise, g));
  return "jump from " + std::string(from) + " to " + std::string(to) + buf;
}

std::string unreachable_jump_message(int from_pole, int to_pole, double distance, double rise, double v0, double g) {
  return unreachable_jump_message("pole " + std::to_string(from_pole), "pole " + std::to_string(to_pole), distance,
                                  rise, v0, g);
}

}  // namespace meihua
