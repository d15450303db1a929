// meihua core: the routine -> keys generator (docs/design.md §2, §3, §6). A performance's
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

#include "core/error.h"
#include "core/performance.h"
#include "core/choreography/posers.h"
#include "core/anim/rig.h"

#include <array>
#include <vector>

#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace meihua {

// Errors of the choreographer point at the routine item at fault ("/routine/4"; none for
// the stage or the start) and say it again in the message: "routine[4] (action AS4):
// PF3: pole 9 is out of reach ...".

// Routine-item parameters that belong to the choreographer rather than one poser.
struct ChoreographyParam {
  std::string_view name;
  float value, min, max;
  std::string_view doc;
};
std::span<const ChoreographyParam> choreography_params();

// How long an item lasts with the posers' defaults (duration 0, no timing parameters):
// a stance action after `prev_action` (the sum of its planned posers' times; -1 when the
// graph plans no such action), and a jump whose flight takes `flight` seconds.
double default_action_duration(std::string_view prev_action, std::string_view action);
double default_jump_duration(double flight);

// Replaces performance.timeline with the keys generated from its poles and routine
// (the default 1.70 m skeleton, or `skeleton`). On error the timeline is left as it
// was. Errors: bad poles or start poles, an unknown pole, action or gesture, a step
// that moves no foot or both feet, an unreachable jump (naming both poles and the least
// v0), a pose the legs cannot reach, or generated keys that fail check_reach().
std::optional<Error> generate_timeline(Performance& performance);
std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton);

// The generator between two routine items: the pose the next item starts from, the
// body and hand clocks, the previous stance action and gesture, and how many keys each
// track and how many jump spans the timeline has so far (the keys before the item).
struct ChoreographyState {
  PoseState pose;
  double body_t = 0.0, hand_t = 0.0;
  std::string prev_action = "AS1", prev_gesture = "HA1";
  int groups = 0;
  std::array<size_t, kTrackCount> keys{};
  size_t jumps = 0;
};

// generate_timeline that also fills *states with routine.size() + 1 entries: states[i]
// is the generator before item i, states.back() after the last item.
std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton,
                                                   std::vector<ChoreographyState>* states);
// Regenerates items [first, end): keeps the keys and jump spans the timeline has before
// (*states)[first] and generates the rest from that state (states from a generation of
// this stage whose items before `first` are unchanged). Updates *states. When states
// do not fit the routine, regenerates everything. Same errors as generate_timeline.
std::optional<Error> regenerate_from(Performance& performance, const Skeleton& skeleton, size_t first,
                                                 std::vector<ChoreographyState>* states);
// Generates one item (for planners that try moves): from `state`, appending keys to
// `timeline` (only the last key of each track is read), then advances `state`.
// `routine_index` labels messages and jump spans. No reach check (check_reach over the
// item's interval does it). On error state and timeline are unspecified.
std::optional<Error> generate_item(const Performance& stage, const RoutineItem& item, int routine_index,
                                               const Skeleton& skeleton, ChoreographyState& state, Timeline& timeline);
// The state before the first item of a routine on `stage` (its poles, start, fps, g),
// with the start keys in *keys; nullopt when the start cannot be stood on.
std::optional<ChoreographyState> start_state(const Performance& stage, const Skeleton& skeleton, Timeline* keys);

// Samples the eased tracks every `step` seconds over the whole timeline (and at every
// key) and checks each limb's root-to-end distance: legs (pelvis key + rotated hip
// offset to the foot key's sole - rotated sole offset) within [|L1-L2| + 1 cm,
// 0.97 (L1+L2)], arms (shoulder to palm, plus or minus the grip length) likewise.
// Returns the first violation ("left leg at t = 3.200 s: 0.981 of its length") or nullopt.
std::optional<Error> check_reach(const Performance& performance, const Skeleton& skeleton, double step);
// The same over [t0, t1] only: the frame times i * step inside it and the keys inside it.
std::optional<Error> check_reach(const Performance& performance, const Skeleton& skeleton, double step,
                                       double t0, double t1);

}  // namespace meihua
