// meihua core: the built-in demo performance (docs/design.md §9: with no file given, every
// command uses it). A 21-pole competition stage - tops 1.2-2.5 m high, 0.6-1.8 m
// apart - and a routine of more than 30 s: stance and forward steps, side steps,
// continuous triangle steps (AS4, AS4), a turn, standing two-foot jumps, jumps between
// poles of different distance and height (low and high arcs), and lion-head gestures
// from the hand graph. The timeline is generated (generate_timeline) and included.
#pragma once

#include "core/error.h"
#include "core/performance.h"

#include <optional>
#include <string>

namespace meihua {

// The demo with its generated keys. Never fails (tests/core/demo_performance_tests.cc
// holds the demo to every invariant); a failed MEIHUA_CHECK (core/check.h) if the shipped
// graphs or the demo itself were broken by an edit.
Performance make_demo_performance();

// The same stage and routine without keys (timeline empty), e.g. to regenerate.
Performance make_demo_routine();

// Appends in-place items (stands and gestures, no pole changes) to `demo`'s routine and
// regenerates until its timeline has at least `min_keys` keys (`meihua demo --min-keys`).
// Returns the error when the lengthened routine does not generate or adds no keys.
std::optional<Error> lengthen_demo(Performance& demo, size_t min_keys);

}  // namespace meihua
