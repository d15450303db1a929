// meihua editor: the beat in the editor (no ImGui). Snapping times to the tempo map's
// beats and sub-beats, tap tempo, and the undoable edits of the tempo map and the audio
// reference.
#pragma once

#include "core/performance.h"
#include "core/tempo.h"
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
// Sets, changes or (nullopt) removes the tempo map; refuses settings check_tempo refuses.
Result set_tempo(EditorModel& model, const std::optional<TempoSettings>& tempo, uint64_t merge = 0);
// Names a drum recording (as it will be written in the file: relative to the file's folder
// when it is inside it) or, with "", none.
Result set_audio_path(EditorModel& model, const std::string& audio);

}  // namespace meihua::ui
