// meihua core: the rhythm controls (docs/performance_format.md, "Rhythm"). A routine item's
// length is in beats of the performance's tempo map, so a tempo change retimes the
// routine; exaggeration scales the posers' amplitudes about their neutral values; the
// timing divides an item's beats among its phases and puts its accent (the foot contact,
// the landing, a gesture's peak) on a chosen beat; "land on the beat" and "fit to the
// drum" choose jump speeds and item lengths so that contacts fall on beats.
//
// Everything here is core: the editor's Rhythm panel and `meihua rhythm` call it.
#pragma once

#include "core/choreography/choreography.h"
#include "core/performance.h"
#include "core/choreography/posers.h"
#include "core/rhythm/tempo.h"

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace meihua {

// ---- tempo -------------------------------------------------------------------------

// The tempo map a performance plays at: its own, else kDefaultBpm from 0 s.
TempoMap performance_tempo(const Performance& performance);
// Seconds that `beats` beats last from time t0 under `tempo` (exactly beats * 60 / bpm
// when no tempo change falls inside).
double beats_to_seconds(const TempoMap& tempo, double t0, double beats);

// ---- exaggeration --------------------------------------------------------------------

// A poser parameter that is an amplitude: exaggeration x makes it
// neutral + (value - neutral) * x (0: no motion of that kind, 1: as designed).
struct AmplitudeParam {
  Poser poser;
  std::string_view name;
  float neutral;
};
std::span<const AmplitudeParam> amplitude_params();
// The factor an item is generated with: global * item, within [0, kMaxExaggeration].
float item_exaggeration(const Performance& performance, const RoutineItem& item);
// Scales the amplitude parameters of `poser` in `params` (the value set there, else the
// default) by `x` and keeps each inside its accepted range; each one that had to be
// kept inside is appended to *clamped ("PT2 depth 0.62 m -> 0.6 m (its largest)").
// Does nothing when x == 1.
void exaggerate_params(Poser poser, PoserParams& params, float x, std::string* clamped);

// ---- lengths in beats ------------------------------------------------------------------

// Gives every item of the routine a length in beats: those with beats == 0 get what
// their generated length is at the current tempo (so a later tempo change retimes them
// too). Regenerates first; on error nothing changes. `skeleton` as generate_timeline's.
std::optional<Error> pin_item_beats(Performance& performance, const Skeleton& skeleton);
// Sets the tempo map (nullopt: none, the default tempo), keeping every item's length in
// beats (pinned first), and regenerates. Hand edits' time offsets scale with their
// item's new length. On error the performance is left as it was.
std::optional<Error> set_tempo(Performance& performance, const Skeleton& skeleton,
                                           std::optional<TempoMap> tempo);

// Regenerates `next`, a copy of `old` with other rhythm controls (tempo, exaggeration,
// lengths, timing), re-applying old's hand edits to their regenerated keys with each
// time offset scaled by its item's new length over its old one (edits that no longer
// fit between their neighbours are dropped). next.edits becomes what the new timeline carries.
std::optional<Error> regenerate_rhythm(const Performance& old, Performance& next, const Skeleton& skeleton);

// ---- land on the beat -----------------------------------------------------------------

struct BeatLanding {
  bool ok = false;
  float v0 = 0.0f;        // the launch speed that lands on the beat
  bool high_arc = false;  // and its arc
  double flight = 0.0;    // seconds
  double landing = 0.0;   // the landing time the item then has, seconds (on `beat_time`)
  double beat_time = 0.0; // the beat it lands on
  std::string why;        // when !ok: one line
};
// For jump item `index` of a generated performance: the V0 (either arc, the low one
// first) whose flight time, with the item's anticipation and push as generated, puts
// the landing on the next beat after the one it would need at least (the first beat at
// or after take-off plus the shortest flight), trying later beats while no V0 up to
// `max_v0` lands on one, up to 4 beats on. Does not change the performance.
BeatLanding land_on_beat(const Performance& performance, size_t index, float max_v0);
// land_on_beat, then sets the item's v0 and arc and regenerates.
BeatLanding apply_land_on_beat(Performance& performance, const Skeleton& skeleton, size_t index, float max_v0);

// ---- fit to the drum -------------------------------------------------------------------

struct FitReport {
  size_t items = 0;       // items with a contact that were fitted
  double worst = 0.0;     // largest |contact - nearest drum beat| over the contacts inside the recording, seconds
  double outlasts = 0.0;  // seconds the fitted routine lasts past the drum's last beat (0: none)
  double overrun_beats = 0.0;  // beats the routine needs past the drum's last beat, at its shortest (0: it fits)
  size_t contacts_after = 0;   // contacts later than half a beat after the drum's last beat (not in `worst`)
  size_t tempo_changes = 0;    // in the fitted tempo map
  std::optional<Error> error;  // set on failure (the performance unchanged)
};
// The tempo map through `beats` (seconds, increasing, at least two): beat k of the map
// within `tolerance` of beats[k], with the fewest tempo changes a left-to-right pass
// needs (each segment at the one tempo that keeps the most beats after it within the
// tolerance). A steady drum gives one tempo; a ramp, changes where it ramps.
TempoSettings tempo_through_beats(std::span<const double> beats, int beats_per_bar, double tolerance);
// Retimes the routine so that every foot contact and landing falls on a beat of `beats`
// (seconds, increasing; at least two): the tempo map becomes tempo_through_beats(beats)
// with a 5 ms tolerance, and each body item's length and accent are set to whole beats
// so its accent falls on the first beat it can reach (the first accent on the drum's
// first beat or later). The routine is kept inside the recording: while it would end
// after the drum's last beat, items give up beats (the one furthest above its least
// length first; at the least a phase runs twice as fast as designed, a jump keeps its
// flight and 0.15 s, a beat follows each accent). When even that is too long,
// `overrun_beats` says by how many beats; the contacts past the recording are counted in
// `contacts_after` and left out of `worst`. Regenerates.
FitReport fit_to_beats(Performance& performance, const Skeleton& skeleton, std::span<const double> beats);
// The largest distance of any contact of a generated performance from its nearest beat.
double worst_contact_offset(const Performance& performance, std::span<const double> beats);

}  // namespace meihua
