// meihua core: the routine -> keys generator (SPEC §2, §3, §6). A performance's
// routine (actions, jumps and lion-head gestures, in order) is planned through the
// shipped Stance Action Graph and hand graph, and every planned poser yields its key.
//
// Timing (ours): the posers of one foot action or jump run one after the other, each
// track moving only between its own poser's start and key (a still track gets an anchor
// key, a copy of its last key, where its next motion starts), so the body never drifts
// between keys. A gesture item does not advance the body: it starts at the body's
// current time (or when the previous gesture ends, if later) and runs with the next
// body items. Jumps: the Action phase is two ballistic segments per track (take-off ->
// apex group -> landing) whose length is the chosen arc's flight time, so
// evaluate_track gives the projectile path under the performance's g.
//
// Jump distance (ours): R and the rise are measured between the pelvis (centre of mass)
// at take-off, above the middle of the take-off soles with the legs at
// `takeoff_extension`, and the pelvis at landing contact, above the middle of the
// landing soles at `landing_extension` (below the standing height: the Reaction).
#pragma once

#include "core/performance.h"
#include "core/rig.h"

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace meihua {

struct ChoreographyError {
  int routine_index = -1;  // the routine item at fault, -1 for the stage or the start
  std::string message;     // one line: "routine[4] (action AS4): PF3: pole 9 is out of reach ..."
};

// Routine-item parameters that belong to the choreographer rather than one poser.
struct ChoreographyParam {
  std::string_view name;
  float value, min, max;
  std::string_view doc;
};
std::span<const ChoreographyParam> choreography_params();

// Replaces performance.timeline with the keys generated from its poles and routine
// (the default 1.70 m skeleton, or `skeleton`). On error the timeline is left as it
// was. Errors: bad poles or start poles, an unknown pole, action or gesture, a step
// that moves no foot or both feet, an unreachable jump (naming both poles and the least
// v0), a pose the legs cannot reach, or generated keys that fail check_reach().
std::optional<ChoreographyError> generate_timeline(Performance& performance);
std::optional<ChoreographyError> generate_timeline(Performance& performance, const Skeleton& skeleton);

// Samples the eased tracks every `step` seconds over the whole timeline (and at every
// key) and checks each limb's root-to-end distance: legs (pelvis key + rotated hip
// offset to the foot key's sole - rotated sole offset) within [|L1-L2| + 1 cm,
// 0.97 (L1+L2)], arms (shoulder to palm, plus or minus the grip length) likewise.
// Returns the first violation ("left leg at t = 3.200 s: 0.981 of its length") or nullopt.
std::optional<std::string> check_reach(const Performance& performance, const Skeleton& skeleton, double step);

}  // namespace meihua
