// meihua core: changing the flight time of a keyed jump (the editor's V0, arc and g edits
// retime the flight this way; docs/design.md §6).
#pragma once

#include "core/performance.h"

#include <span>

namespace meihua {

// The times of a jump span by index: 0 anticipate_start, 1 takeoff, 2 landing,
// 3 recover_end (any other index: recover_end).
double& span_field(JumpSpan& s, int field);
// Raises each time of the span to at least the one before it.
void order_span(JumpSpan& s);
// Index of a key of `keys` within `tolerance` seconds of t, or -1.
int key_near(std::span<const Key> keys, double t, double tolerance);

// Gives the flight from `takeoff` to `landing` the length `new_flight` (seconds, > 0).
// Keys strictly inside (takeoff, landing) scale with the flight; keys and span times at
// or after the landing shift by the change of flight time (times within `same_instant`
// of the landing count as at it). Mid-flight keys of the pelvis and feet move onto the
// new projectile path of the pelvis from its takeoff key to its landing key, the feet
// keeping their offset from the pelvis, so the flight stays one parabola. Without
// mid-flight pelvis keys only the times change.
void retime_flight(Performance& doc, double takeoff, double landing, double new_flight, double same_instant = 1e-6);

}  // namespace meihua
