// meihua core: a whole performance (docs/design.md §7): the stage, the routine and the keys.
// The routine is what the choreographer writes; generating it yields the keys; the
// editor's edits change keys only; a performance file stores all three.
#pragma once

#include "core/rhythm/tempo.h"
#include "core/anim/timeline.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace meihua {

constexpr std::string_view kPerformanceFormat = "meihua-performance";
constexpr int kPerformanceVersion = 2;  // 2: item lengths in beats, exaggeration and timing
constexpr int kOldestPerformanceVersion = 1;  // 1: item lengths in seconds (read, converted)
// The tempo of a performance without a tempo map (and the one version-1 files' seconds are
// converted at): 120 BPM, a beat every 0.5 s, the first beat at 0 s.
constexpr double kDefaultBpm = 120.0;
// Exaggeration factors lie in [0, kMaxExaggeration] (1 = as designed).
constexpr float kMaxExaggeration = 2.0f;
// Swing: the accent is moved late (> 0) or early (< 0) by at most this fraction of a beat.
constexpr double kMaxSwing = 0.5;

// A plum-blossom pole: a vertical cylinder whose top disc a foot stands on.
struct Pole {
  int id = 0;              // unique, >= 0; how routine items and keys name the pole
  glm::vec2 ground{0.0f};  // (x, z) of the pole's axis on the floor, metres
  float height = 1.5f;     // top disc height above the floor (y), metres, > 0
  float radius = 0.15f;    // top disc radius, metres, > 0

  glm::vec3 top() const { return {ground.x, height, ground.y}; }
};

// Jump parameters (docs/design.md §6): launch speed of the centre of mass and the arc to take.
struct JumpParams {
  float v0 = 4.5f;        // m/s, > 0
  bool high_arc = false;  // false: the low root of R = V0² sin 2θ / g; true: the high one
};

// How an item's length divides among its phases (docs/performance_format.md, "Rhythm"):
// anticipation (the keys before the foot leaves / the push), action (up to the accent:
// the foot contact, the landing or a gesture's peak), reaction (after the accent), hold
// (still at the end). Weights, not beats: all zero = the design's proportions, no hold.
struct ItemTiming {
  double anticipation = 0.0, action = 0.0, reaction = 0.0, hold = 0.0;  // each >= 0
  double accent = -1.0;  // beats from the item's start where the accent falls; < 0: where the weights put it
  double swing = 0.0;    // the accent late (> 0) or early (< 0) by this fraction of a beat, |swing| <= kMaxSwing
  bool is_default() const {
    return anticipation == 0.0 && action == 0.0 && reaction == 0.0 && hold == 0.0 && accent < 0.0 && swing == 0.0;
  }
  bool operator==(const ItemTiming&) const = default;
};

struct RoutineItem {
  enum class Kind : uint8_t { action, jump, gesture };
  Kind kind = Kind::action;
  // action: the stance configuration's target action (e.g. "AS4"); the source is the
  //         previous item's action. jump: "standing" (two-foot jump, may change poles) or
  //         "pole" (between poles). gesture: a hand-graph action (lion-head gesture).
  std::string name;
  int left_pole = -1, right_pole = -1;  // poles the feet stand on when the item ends
                                        // (-1: stays where it is)
  double beats = 0.0;                   // length in beats of the tempo map (a jump's includes its
                                        // flight, which stays physics); 0 = the posers' defaults
  float exaggerate = 1.0f;              // amplitude factor in [0, kMaxExaggeration], times the global one
  ItemTiming timing;
  JumpParams jump;                      // jumps only
  std::map<std::string, float> params;  // poser parameters (lift, crouch, ...)
};
std::string_view routine_kind_name(RoutineItem::Kind kind);

// A hand edit of a generated key, kept relative to the key its routine item generates
// (core/choreography/routine_edits.h), so the edit survives when the routine is regenerated.
struct KeyEdit {
  TrackId track = TrackId::pelvis;
  int item = -1;                // routine item whose keys it edits; -1: the start keys
  int key = 0;                  // the key's index among that item's keys on the track
  double dt = 0.0;              // seconds added to the generated time
  glm::vec3 offset{0.0f};       // added to the generated position (swivel tracks: x)
  float dyaw = 0.0f;            // radians added to the generated yaw
  std::optional<Ease> ease;     // replaces the generated ease
  std::optional<Interp> interp; // replaces the generated interpolation
};

// What generating one routine item gave (derived, not saved): its interval, its accent
// (foot contact, landing or gesture peak) and, when the rig could not reach the
// exaggerated pose, the factor it was clamped to and why.
struct ItemReport {
  double start = 0.0, end = 0.0;  // seconds
  double accent = -1.0;           // seconds; -1: the item has none (AS1 stand)
  std::vector<double> contacts;   // foot contacts and landings, seconds, in time order
  double flight = 0.0;            // jumps: the flight, seconds (physics)
  float exaggerate = 1.0f;        // the factor used (the asked one unless clamped)
  std::string clamp;              // "" or one line: what was clamped and why
};

struct Performance {
  std::string name = "untitled";
  double fps = 30.0;          // frames per second of playback and export, > 0
  double g = 9.81;            // gravity, m/s², > 0
  std::vector<Pole> poles;
  int start_left_pole = -1, start_right_pole = -1;  // where the feet stand at t = 0
  float start_yaw = 0.0f;                           // initial heading, radians about +Y
  std::vector<RoutineItem> routine;
  Timeline timeline;          // the keys
  std::optional<TempoMap> tempo;  // the beat (bars, beats, tempo changes); none: seconds only
  std::string audio;              // the drum recording's path as written in the file ("" = none);
                                  // relative to the file's folder (resolve_audio_path)
  std::vector<KeyEdit> edits; // hand edits of generated keys (recorded when the routine changes)
  float exaggerate = 1.0f;    // the whole routine's amplitude factor in [0, kMaxExaggeration]

  // Derived by generate_timeline (not saved): one per routine item, what its keys came to.
  std::vector<ItemReport> reports;

  // The pole with this id, or nullptr.
  const Pole* find_pole(int id) const;
};

// The stage of `doc` in a fresh Performance: fps, g, the poles, the start stance and
// heading, and the rhythm a routine is generated at (the tempo map, which turns item
// lengths in beats into seconds, and the whole routine's exaggeration); no routine,
// keys, audio or edits (what generating a routine on that stage starts from).
Performance stage_of(const Performance& doc);

}  // namespace meihua
