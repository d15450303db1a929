// meihua core: a whole performance (docs/design.md §7): the stage, the routine and the keys.
// The routine is what the choreographer writes; generating it yields the keys; the
// editor's edits change keys only; a performance file stores all three.
#pragma once

#include "core/tempo.h"
#include "core/timeline.h"

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace meihua {

constexpr std::string_view kPerformanceFormat = "meihua-performance";
constexpr int kPerformanceVersion = 1;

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

struct RoutineItem {
  enum class Kind : uint8_t { action, jump, gesture };
  Kind kind = Kind::action;
  // action: the stance configuration's target action (e.g. "AS4"); the source is the
  //         previous item's action. jump: "standing" (two-foot jump, may change poles) or
  //         "pole" (between poles). gesture: a hand-graph action (lion-head gesture).
  std::string name;
  int left_pole = -1, right_pole = -1;  // poles the feet stand on when the item ends
                                        // (-1: stays where it is)
  double duration = 0.0;                // seconds; 0 = the posers' defaults
  JumpParams jump;                      // jumps only
  std::map<std::string, float> params;  // poser parameters (lift, crouch, ...)
};
std::string_view routine_kind_name(RoutineItem::Kind kind);

// A hand edit of a generated key, kept relative to the key its routine item generates
// (core/routine_edits.h), so the edit survives when the routine is regenerated.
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

  // The pole with this id, or nullptr.
  const Pole* find_pole(int id) const;
};

// The stage of `doc` in a fresh Performance: fps, g, the poles, the start stance and
// heading; no routine, keys, tempo, audio or edits (what generating a routine on that
// stage starts from).
Performance stage_of(const Performance& doc);

}  // namespace meihua
