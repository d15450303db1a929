// meihua core: keys and tracks (docs/design.md §2, §4, §6, §7). The routine generates keys; the
// editor edits keys; sampling a time eases between keys and solves the limbs.
//
// Spaces and units: seconds; metres; radians. Pelvis and foot keys are in world space;
// hand keys are in the pelvis *heading frame* (origin at the pelvis key position, +Z the
// pelvis heading, +Y up), so the hands travel with the body; swivel keys hold an angle.
#pragma once

#include "core/anim/easing.h"

#include <glm/glm.hpp>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace meihua {

enum class TrackId : uint8_t {
  pelvis, left_foot, right_foot, left_hand, right_hand,
  left_arm_swivel, right_arm_swivel, left_leg_swivel, right_leg_swivel,
  kCount
};
constexpr int kTrackCount = static_cast<int>(TrackId::kCount);
// "pelvis", "left_foot", ..., "right_leg_swivel".
std::string_view track_name(TrackId track);
std::optional<TrackId> parse_track(std::string_view name);
bool is_swivel_track(TrackId track);

// The ten posers (docs/design.md §2) plus `manual` for keys an animator inserted.
enum class Poser : uint8_t { PF1, PF2, PF3, PT1, PT2, PT3, PH1, PH2, PH3, PH4, manual };
constexpr int kPoserCount = 11;
// "PF1" ... "PH4", "manual".
std::string_view poser_name(Poser poser);
std::optional<Poser> parse_poser(std::string_view name);

// How a track's value travels from a key to the next one.
enum class Interp : uint8_t {
  bezier,     // along the key's Ease timing curve
  hold,       // stays at this key's value until the next key (a step key)
  ballistic,  // projectile flight under gravity g from this key to the next (jumps, docs/design.md §6)
};
std::string_view interp_name(Interp interp);
std::optional<Interp> parse_interp(std::string_view name);

struct Key {
  double time = 0.0;            // seconds from the start of the performance
  Poser poser = Poser::manual;  // the poser that made the key
  glm::vec3 position{0.0f};     // pelvis: pelvis joint, world; feet: sole point, world;
                                // hands: palm centre, pelvis heading frame; swivel: x = angle
  float yaw = 0.0f;             // heading about +Y, radians (pelvis, feet); 0 elsewhere
  Interp interp = Interp::bezier;  // how the value moves from this key to the next
  Ease ease = Ease::ease_in_out(); // timing of the segment to the next key (bezier only)
  int pole = -1;                // pole id a foot key stands on; -1 = not on a pole
  int group = -1;               // keys with one group id were made by one concurrent poser
                                // group (e.g. {PF1(L), PF1(R), PT3}); -1 = none
  std::map<std::string, float> params;  // the poser parameters that made it (lift, crouch, ...)
};

struct Track {
  TrackId id = TrackId::pelvis;
  std::vector<Key> keys;  // strictly increasing time
};

// A jump as the timeline shows it: three phases between four times (docs/design.md §6).
struct JumpSpan {
  double anticipate_start = 0.0;  // pelvis starts lowering
  double takeoff = 0.0;           // feet leave the pole
  double landing = 0.0;           // feet touch the landing pole
  double recover_end = 0.0;       // pelvis back at standing height
  int routine_index = -1;         // the routine item it came from
  int from_pole = -1, to_pole = -1;
};

struct Timeline {
  std::array<Track, kTrackCount> tracks;  // indexed by TrackId
  std::vector<JumpSpan> jumps;            // in time order

  Timeline();
  Track& track(TrackId id) { return tracks[static_cast<size_t>(id)]; }
  const Track& track(TrackId id) const { return tracks[static_cast<size_t>(id)]; }
  // Time of the last key of any track (0 when empty).
  double duration() const;
  size_t key_count() const;
};

// Index of the last key with time <= t (binary search), or -1 before the first key.
int find_segment(std::span<const Key> keys, double t);
// The same, trying `hint` and the segment after it first (playback moves forward a frame
// at a time, so the previous frame's segment is nearly always the answer): O(1) then,
// else the binary search. Any hint gives the same answer; only the cost differs.
int find_segment(std::span<const Key> keys, double t, int hint);

// A track's value at one time.
struct TrackValue {
  glm::vec3 position{0.0f};  // same space as the track's keys
  float yaw = 0.0f;          // radians
  int segment = -1;          // key index at or before t (-1 before the first key)
  float fraction = 0.0f;     // eased fraction within the segment, 0 at a key
};
// Value of `keys` at time t: before the first key its value, after the last key the last
// value; between keys by the left key's interp (bezier: its Ease over the interval; hold:
// the left value; ballistic: projectile flight under gravity g (m/s², along -Y) that leaves
// the left key and lands on the right key after the interval, horizontal motion uniform).
// Yaw takes the shorter way round. Empty keys give the default value.
TrackValue evaluate_track(std::span<const Key> keys, double t, double g);
// The same, with a segment hint for find_segment (e.g. the previous frame's segment).
TrackValue evaluate_track(std::span<const Key> keys, double t, double g, int hint);
// Every track of `timeline` at time t: values[i] becomes evaluate_track(track i, t, g,
// values[i].segment), so each value's previous segment is its hint. The same values; the
// tracks of one poser group (which share key times and eases) solve their ease once.
void evaluate_tracks(const Timeline& timeline, double t, double g, std::span<TrackValue, kTrackCount> values);

}  // namespace meihua
