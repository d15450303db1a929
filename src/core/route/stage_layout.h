// meihua core: stage layouts for a new performance - the competition stage, a line, a
// grid, or a random stage that keeps the rules of a real one - and the rules themselves.
//
// Rules of a real stage (checked by check_stage_rules, kept by every layout here):
// top discs 1.2-2.5 m above the floor, every pole's nearest neighbour 0.4-1.8 m away
// (axis to axis), and no two top discs overlapping (axis distance > r1 + r2).
// Layouts put their first two poles side by side at the front (line, grid, random: pole 0
// on the performer's left when facing +Z; competition: the demo's stage as it is) so a
// new performance starts with a foot on each.
#pragma once

#include "core/error.h"
#include "core/performance.h"

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meihua {

constexpr float kStageMinHeight = 1.2f, kStageMaxHeight = 2.5f;        // metres
constexpr float kStageMinNeighbour = 0.4f, kStageMaxNeighbour = 1.8f;  // metres, axis to axis
constexpr int kStageMaxPoles = 10000;

struct StageLayoutSpec {
  enum class Kind : uint8_t { competition, line, grid, random };
  Kind kind = Kind::competition;
  int count = 0;           // line, random: number of poles
  int rows = 0, cols = 0;  // grid
  uint32_t seed = 1;       // random
};

// Parses "competition", "line:N", "grid:RxC" or "random:N". Errors are one line saying
// what is wrong ("layout line:1: a line needs 2 to 10000 poles").
std::optional<Error> parse_stage_layout(std::string_view text, StageLayoutSpec* out);
std::string format_stage_layout(const StageLayoutSpec& spec);

// The poles of a layout, ids 0, 1, ... in order.
std::vector<Pole> make_stage_layout(const StageLayoutSpec& spec);

// The first rule a stage breaks, one line naming the poles ("poles 3 and 7: top discs
// overlap (0.25 m apart, radii 0.15 m + 0.15 m)"), or nullopt.
std::optional<Error> check_stage_rules(std::span<const Pole> poles);

// A new performance on `poles`: a foot on each of poles[0] and poles[1] (the left foot on
// the one further along +X; one pole: both feet on it), facing square to them, an empty
// routine, the generated start keys. Throws
// std::invalid_argument when the stage cannot be stood on.
Performance make_new_performance(std::vector<Pole> poles, std::string name);

}  // namespace meihua
