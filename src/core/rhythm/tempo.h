// meihua core: the tempo map. It turns musical time (beats, bars) into seconds and back:
// a starting BPM, the time of the first beat (beat 0), the beats in a bar, and tempo
// changes at given beats (from that beat on, the new BPM holds).
//
// Beats are counted from 0 at `first_beat`; times before it have negative beats at the
// starting BPM. Bars are numbered from 1: beat 0 starts bar 1, beat `beats_per_bar` bar 2;
// the beats in a bar are numbered from 1. The meter never changes; tempo changes only
// change how long a beat lasts. Conversions are exact inverses (up to rounding) and cost
// O(log changes).
#pragma once

#include "core/error.h"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meihua {

// Limits a tempo map must keep (the file reader and the editor refuse values outside).
constexpr double kMinBpm = 20.0;
constexpr double kMaxBpm = 400.0;
constexpr double kMaxFirstBeatSeconds = 86400.0;  // |first_beat| at most a day
constexpr int kMaxBeatsPerBar = 32;
constexpr double kMaxTempoChangeBeat = 1e6;       // a tempo change at beat 1e6 is ~2 days at 400 BPM
constexpr size_t kMaxTempoChanges = 10000;

// From beat `beat` (> 0, fractional allowed) on, the tempo is `bpm`.
struct TempoChange {
  double beat = 0.0;
  double bpm = 120.0;
  bool operator==(const TempoChange&) const = default;
};

struct TempoSettings {
  double bpm = 120.0;          // starting tempo, beats per minute, in [kMinBpm, kMaxBpm]
  double first_beat = 0.0;     // time of beat 0, seconds (may be negative: a pick-up)
  int beats_per_bar = 4;       // in [1, kMaxBeatsPerBar]
  std::vector<TempoChange> changes;  // beats strictly increasing, each > 0
  bool operator==(const TempoSettings&) const = default;
};

// What is wrong with a tempo setting: `field` is where, relative to the tempo object, as a
// JSON pointer tail ("bpm", "changes/2/beat"); `message` is one line.
// The first problem of `settings` (its pointer where the value sits in a performance
// file: "/tempo/bpm", "/tempo/changes/2/beat"), or nullopt when a TempoMap can be made
// from it.
std::optional<Error> check_tempo(const TempoSettings& settings);

// A position in bars: bar from 1 (0, -1, ... before the first beat), beat in the bar from
// 1, and the fraction of that beat in [0, 1).
struct BarBeat {
  int64_t bar = 1;
  int beat = 1;
  double fraction = 0.0;
  bool operator==(const BarBeat&) const = default;
};

// A line of the beat grid between two times (for a timeline to draw).
struct GridLine {
  double time = 0.0;
  double beat = 0.0;
  bool bar = false;   // the first beat of a bar
  bool whole = false; // a whole beat (not a sub-beat)
};

class TempoMap {
 public:
  // 120 BPM, first beat at 0 s, 4 beats a bar, no changes.
  TempoMap();
  // Throws std::invalid_argument with check_tempo()'s message when the settings are bad.
  explicit TempoMap(TempoSettings settings);

  const TempoSettings& settings() const { return settings_; }
  bool operator==(const TempoMap& other) const { return settings_ == other.settings_; }

  // Seconds at a (fractional) beat, and the beat at a time. Inverse of each other.
  double time_at(double beat) const;
  double beat_at(double time) const;
  // The tempo in force at a beat / at a time, BPM.
  double bpm_at_beat(double beat) const;
  double bpm_at_time(double time) const;
  // Seconds a beat lasts at `beat`.
  double beat_seconds_at(double beat) const { return 60.0 / bpm_at_beat(beat); }

  // Bar/beat of a beat position, and its label: "3.2" on a beat, "3.2+1/2", "3.2+1/3",
  // "3.2+3/4" on those sub-beats, "3.2+0.37" between them (two decimals).
  BarBeat bar_beat(double beat) const;
  std::string label(double beat) const;
  // The beat at the start of bar `bar` (1-based) and its time.
  double bar_start_beat(int64_t bar) const;

  // The time of the nearest beat (division 1) or sub-beat (2: halves, 3: thirds, 4:
  // quarters) to `time`. Nearest in time: around a tempo change the two neighbours are
  // measured in seconds, not beats. Throws std::invalid_argument for other divisions.
  double snap(double time, int division = 1) const;
  // The same in beats: the snapped beat position.
  double snap_beat(double time, int division = 1) const;

  // Grid lines (beats, and sub-beats when division > 1) with t0 <= time <= t1, in time
  // order, at most max_lines of them (the first ones).
  std::vector<GridLine> grid(double t0, double t1, int division = 1, size_t max_lines = 100000) const;

 private:
  struct Segment {
    double beat;   // where it starts
    double time;   // its start time
    double bpm;
  };
  size_t segment_for_beat(double beat) const;
  size_t segment_for_time(double time) const;

  TempoSettings settings_;
  std::vector<Segment> segments_;  // [0] starts at beat 0; one more per change
};

}  // namespace meihua
