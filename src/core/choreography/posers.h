// meihua core: the ten posers (docs/design.md §2, §6.3). A poser is one motion
// controller: from the current pose state and its parameters it yields ONE key on ONE
// track. The choreographer (choreography.h) runs them in the order the action graph
// plans; the editor can re-run one with other parameters.
//
// Spaces: pelvis and foot positions are world space (pelvis: the pelvis joint; foot:
// the sole point, on a pole's top disc when planted); hand positions are palm centres
// in the pelvis heading frame (+X left, +Y up, +Z forward, origin at the pelvis).
// Units: metres, radians. "Extension" is a leg's hip-to-ankle distance as a fraction of
// its length L1 + L2 (1 = straight). Parameters and their defaults are listed by
// poser_params() and documented in docs/choreography.md.
#pragma once

#include "core/error.h"
#include "core/performance.h"
#include "core/anim/rig.h"
#include "core/anim/timeline.h"

#include <array>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace meihua {

using PoserParams = std::map<std::string, float>;

struct FootState {
  glm::vec3 sole{0.0f};  // sole point, world
  float yaw = 0.0f;      // heading of the foot about +Y, radians
  int pole = -1;         // pole the foot stands on, -1 in the air
};

// The pose the posers read: the current value of every track.
struct PoseState {
  glm::vec3 pelvis{0.0f};             // pelvis joint, world
  float yaw = 0.0f;                   // pelvis heading about +Y, radians (0 faces +Z)
  std::array<FootState, 2> feet{};    // indexed by Side
  std::array<glm::vec3, 2> hands{};   // palm centres, heading frame, indexed by Side
  Side support = Side::left;          // the support foot; the other one is the free foot

  Side free_side() const { return support == Side::left ? Side::right : Side::left; }
  FootState& foot(Side s) { return feet[static_cast<size_t>(s)]; }
  const FootState& foot(Side s) const { return feet[static_cast<size_t>(s)]; }
};

// One parameter of a poser.
struct PoserParam {
  std::string_view name;
  float value;     // default
  float min, max;  // accepted range (inclusive)
  std::string_view doc;
};
// The parameters of a poser with their defaults (empty for Poser::manual).
std::span<const PoserParam> poser_params(Poser poser);
// `params[name]` if set, else the default. Precondition (MEIHUA_CHECK, core/check.h): the
// name is one of poser_params(poser).
float poser_param(Poser poser, const PoserParams& params, std::string_view name);
// Error ("PF2: unknown parameter \"lfit\" (known: lift, tuck, ...)" or "... out of
// range") for the first bad entry of `params`, or nullopt. Names other posers use are
// ignored when `allow_foreign` is set (a routine item's params serve all its posers).
std::optional<Error> check_poser_params(Poser poser, const PoserParams& params, bool allow_foreign = false);

// ---- geometry shared by the posers, the choreographer and tests ----------------------
glm::vec3 rotate_yaw(float yaw, const glm::vec3& v);
// Heading yaw (about +Y) of a forward direction in xz.
float yaw_of(const glm::vec3& forward);
float leg_length(const Skeleton& skeleton);  // L1 + L2 of a leg, metres
float arm_length(const Skeleton& skeleton);  // L1 + L2 of an arm, metres
glm::vec3 hip_position(const Skeleton& skeleton, const glm::vec3& pelvis, float yaw, Side side);
// Ankle joint of a flat foot whose sole point is `sole`, turned to `yaw`.
glm::vec3 ankle_position(const Skeleton& skeleton, const glm::vec3& sole, float yaw);
// Hip-to-ankle distance of one leg, metres.
float leg_distance(const Skeleton& skeleton, const glm::vec3& pelvis, float pelvis_yaw, Side side,
                   const glm::vec3& sole, float foot_yaw);
// Shoulder position in the pelvis heading frame (the spine is rigid), metres.
glm::vec3 shoulder_in_heading_frame(const Skeleton& skeleton, Side side);
// Highest pelvis y with the pelvis at (x, z) = `pelvis_xz` for which the leg to the foot
// has at most `extension` of its length, or nullopt when the foot is too far sideways.
std::optional<float> pelvis_height_for(const Skeleton& skeleton, const glm::vec2& pelvis_xz, float yaw, Side side,
                                       const FootState& foot, float extension);
// The pelvis over the middle of both feet at heading `yaw`, as high as both legs allow
// with at most `extension` of their length; nullopt when a foot is too far sideways.
std::optional<glm::vec3> pelvis_over_feet(const Skeleton& skeleton, const std::array<FootState, 2>& feet, float yaw,
                                          float extension);
// The sole point of a foot set on `pole` at heading `yaw`: the top centre, or, when the
// other foot already stands on that pole, beside it towards this foot's side (kept
// inside the disc).
glm::vec3 sole_on_pole(const Pole& pole, Side side, const FootState& other, float yaw, float spacing);
// True when `sole` lies on the pole's top disc (height within 1 mm, inside the radius).
bool on_pole_top(const Pole& pole, const glm::vec3& sole);

// ---- the poser job ---------------------------------------------------------------------
//
// What each poser does (track; mode):
//   PF1 ShiftFree  (a foot) direct: `target` given, the foot goes there (jumps; pivots);
//                  otherwise the free foot goes to a clearance point between where it is
//                  and `target_pole`, away from the support foot, so the legs never cross.
//   PF2 LiftFoot   (free foot) lifts vertically by `lift` (above the higher of its pole and
//                  `target_pole`, if given), drawn in under the hip by `tuck`.
//   PF3 PlaceFoot  (free foot) onto the top of `target_pole`; an error if out of reach.
//                  (PT2 and PT3 take `target_pole` too, to keep it within reach.)
//   PT1 ShiftWeight(pelvis) over the point `shift` of the way from the feet's middle to
//                  the support foot (0: the middle), at `extension` on the support leg.
//   PT2 Lower      (pelvis) down by `depth` (and, given `target_pole`, low enough for the free
//                  leg to reach it), never folding a leg below `min_extension`.
//   PT3 LiftUp     (pelvis) direct: `target` given (jumps); otherwise rises on the
//                  support leg to `extension`, leaning `lean` of the way to the target.
//   PH1..PH4       (one hand, `side` required) raise / lower (hold) / swing sideways /
//                  thrust forward: palm positions in the heading frame.
struct PoserJob {
  const Skeleton* skeleton = nullptr;  // required
  std::span<const Pole> poles;         // the stage (target_pole and planted feet name these)
  const PoseState* state = nullptr;    // required: the pose before the key
  Poser poser = Poser::PT1;            // not manual
  std::optional<Side> side;            // foot posers: default the free foot; hand posers: required
  int target_pole = -1;                // PF3 (required); PF1 clearance, PF2, PT2, PT3 (optional)
  std::optional<glm::vec3> target;     // PF1 / PT3 direct mode: the sole / pelvis position
  std::optional<float> target_yaw;     // the heading the key turns to (default: unchanged)
  const PoserParams* params = nullptr; // overrides of the defaults; may be null
  double time = 0.0;                   // the key's time, seconds

  Key* key = nullptr;                  // output, caller-owned
  TrackId* track = nullptr;            // output, caller-owned: the track the key belongs to
  Error* error = nullptr;              // optional: why it failed, one line

  // Required pointers, a real poser, a side for hand posers, known parameters in range,
  // an existing target pole where one is needed, finite inputs.
  bool validate() const;
  // False when validate() fails or the pose cannot be reached (the error says which
  // limb, pole and distance); otherwise writes *key and *track.
  bool run() const;
};

}  // namespace meihua
