// meihua editor: the beat in the editor (no ImGui). Snapping times to the tempo map's
// beats and sub-beats, tap tempo, and the undoable edits of the tempo map and the audio
// reference.
#pragma once

#include "core/performance.h"
#include "core/rhythm/tempo.h"
#include "ui/commands.h"

#include <optional>
#include <string>
#include <vector>

namespace meihua::ui {

// What key times and the playhead snap to when the performance has a tempo map.
enum class BeatSnap { off, beat, half, third, quarter };
constexpr int kBeatSnapCount = 5;
const char* beat_snap_name(BeatSnap snap);  // "off", "beat", "1/2", "1/3", "1/4"
int beat_snap_division(BeatSnap snap);      // 0 (off), 1, 2, 3, 4

// `t` moved to the nearest beat or sub-beat of `doc`'s tempo map; unchanged when snapping
// is off, the performance has no tempo map or `t` is not finite.
double snap_to_beat(const Performance& doc, double t, BeatSnap snap);

// Tap tempo: press a key on the beat a few times. Each tap is a clock time (seconds of
// wall time) and, when the playhead was moving, where the playhead was: from the clock
// intervals it takes the tempo, from the playhead times the time of the beat. A pause
// longer than kResetSeconds (or than three of the current intervals) starts a new count.
class TapTempo {
 public:
  static constexpr double kResetSeconds = 2.5;
  static constexpr size_t kMaxTaps = 16;  // the last 16 taps count

  // `playhead`: nullopt when the playhead was not moving at 1x.
  void tap(double clock, std::optional<double> playhead);
  void clear() { taps_.clear(); }
  size_t count() const { return taps_.size(); }

  // The tempo from the taps so far (two at least), least squares over the tap index, in
  // [kMinBpm, kMaxBpm]; nullopt before that or when the taps fall outside those tempi.
  std::optional<double> bpm() const;
  // `base` with the tapped tempo; when every tap had a playhead time, also its first beat:
  // the first tap is the start of a bar, moved back by whole bars to the earliest bar that
  // starts at or after 0 s minus one bar (so the bar lines stay on the taps). Tempo
  // changes of `base` are kept when they still make a valid map, dropped otherwise.
  std::optional<TempoSettings> apply(const TempoSettings& base) const;

 private:
  struct Tap {
    double clock;
    std::optional<double> playhead;
  };
  std::vector<Tap> taps_;
};

// Undoable edits (one history entry each; `merge` folds a drag into one).
//
// The rhythm controls regenerate the routine (core/rhythm/rhythm.h): hand edits stay on their
// keys with their time offsets scaled by their item's new length. When the routine
// cannot be generated (an empty stage, an item that does not generate) a tempo change
// still sets the map and says the keys were left as they were; the other controls are
// refused.

// Sets, changes or (nullopt) removes the tempo map; refuses settings check_tempo refuses.
// Every item keeps its length in beats (items of the posers' default length are first
// given the beats they last now), so the routine is retimed.
Result set_tempo(EditorModel& model, const std::optional<TempoSettings>& tempo, uint64_t merge = 0);
// The whole routine's exaggeration, in [0, kMaxExaggeration]. What the rig cannot reach
// is clamped and said in model.status (and per item: item_clamps).
Result set_exaggeration(EditorModel& model, float x, uint64_t merge = 0);
// The same timing (phase weights, accent, swing) for every item of the routine.
Result set_timing_of_all(EditorModel& model, const ItemTiming& timing, uint64_t merge = 0);
// Retimes the routine so that every foot contact and landing falls on one of `beats`
// (seconds, increasing: the drum's); the tempo map follows the drum. When the routine
// outlasts the recording, the drum's last tempo continues after its last beat (the
// status says by how long).
Result fit_to_drum(EditorModel& model, const std::vector<double>& beats);
// Jump item `index`: the V0 and arc (up to max_v0) whose flight lands on a beat.
Result land_on_beat(EditorModel& model, size_t index, float max_v0 = 8.0f);

// What the exaggeration of each routine item came to, for the routine panel: the factor
// used and the clamp line ("" when nothing was clamped). Empty when the routine does
// not generate. Generated once per document state.
struct ItemRhythm {
  double start = 0.0, end = 0.0;  // seconds
  double beats = 0.0;             // its length in beats of the tempo map
  float exaggerate = 1.0f;
  std::string clamp;
};
const std::vector<ItemRhythm>& item_rhythm(const EditorModel& model);
// Names a drum recording (as it will be written in the file: relative to the file's folder
// when it is inside it) or, with "", none.
Result set_audio_path(EditorModel& model, const std::string& audio);

}  // namespace meihua::ui
