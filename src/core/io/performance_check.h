// meihua core: the checks of meaning a performance file gets after its structure is read
// (part of parse_performance, so `meihua validate`, every command that reads a file and
// every save apply them): everything generating, sampling and rendering rely on.
//
// - routine items name what the graphs know: a stance action (not a jump's), a jump kind,
//   a hand gesture;
// - a foot key that names a pole stands on it: within the pole's radius plus
//   kPoleTolerance of its axis and kPoleTolerance of its top (else the foot would
//   silently stop being planted);
// - a ballistic flight between two keys is one a performer could make: at most
//   kMaxBallisticDistance apart, launched at most kMaxBallisticSpeed.
#pragma once

#include "core/performance.h"

#include <functional>
#include <string>

namespace meihua {

constexpr float kPoleTolerance = 0.25f;           // m
constexpr double kMaxBallisticDistance = 20.0;    // m, key to key
constexpr double kMaxBallisticSpeed = 50.0;       // m/s, the launch speed the flight implies

// Calls `report(json_pointer, message)` for each problem, in file order within a section.
void check_performance_meaning(const Performance& performance,
                               const std::function<void(const std::string&, std::string)>& report);

}  // namespace meihua
