// meihua audio: synthetic drum tracks with known beats, for the beat tracker's tests and
// benchmark (and to try `meihua beats` without a recording). Deterministic: the same
// arguments give the same samples.
#pragma once

#include "audio/decode.h"

#include <cstdint>
#include <vector>

namespace meihua::audio {

struct SynthTrack {
  std::vector<float> samples;  // mono, in [-1, 1]
  int sample_rate = 44100;
  std::vector<double> beats;   // the true beat times, seconds
};

// The track as a decoded mono WAV recording would give it (what the trackers take).
DecodedAudio as_decoded_audio(const SynthTrack& track);

// A metronome: a 3 ms, 2 kHz click on every beat (the first of each bar a little louder,
// at 2.6 kHz), over low noise at -60 dB.
SynthTrack click_track(double bpm, double first_beat, double seconds, int sample_rate = 44100,
                       int beats_per_bar = 4);

// A drum pattern with accents: a low drum on every beat (the bar's first beat loudest,
// the others at 0.7), a soft cymbal tick (0.3) on every off-beat, and on the last beat
// of every second bar two more strokes (0.35) on the sixteenths around the tick, a short
// roll; over noise at -50 dB.
SynthTrack drum_pattern(double bpm, double first_beat, double seconds, int sample_rate = 44100,
                        int beats_per_bar = 4);

// ---- a test set of drum tracks with known beats --------------------------------------

// Beat grids (the intended beat times, seconds, every beat before `seconds` - 0.05).
// A steady tempo from `first_beat`.
std::vector<double> steady_beats(double bpm, double first_beat, double seconds);
// A tempo that holds at bpm0 until ramp_from, moves linearly in time to bpm1 at ramp_to,
// then holds.
std::vector<double> ramp_beats(double bpm0, double bpm1, double first_beat, double ramp_from, double ramp_to,
                               double seconds);
// A live drummer's slow drift: the tempo is bpm * (1 + drift * sin(2 pi t / period)).
std::vector<double> drifting_beats(double bpm, double drift, double period, double first_beat, double seconds);

enum class DrumStyle {
  // The lion-dance drum: a big drum stroke on every beat, accented on beats 1 and 3
  // (1.0) with beats 2 and 4 soft (0.45); a roll of sixteenths over the last two beats of
  // every fourth bar; a crash cymbal on the first beat of every fourth bar; Chinese
  // cymbals (a bright, ringing crash, 0.3) on every off-beat.
  lion_dance,
  // Steady rock: kick on 1 and 3 (and on the off-beat after 3), snare on 2 and 4,
  // closed hi-hat on every eighth.
  rock,
};

struct DrumOptions {
  DrumStyle style = DrumStyle::rock;
  std::vector<double> beats;    // the intended beats (the track's true beats)
  double seconds = 30.0;
  int sample_rate = 44100;
  int beats_per_bar = 4;
  double jitter_ms = 0.0;       // each beat's strokes come early or late by a normal deviate of this sigma
  double silence = 0.0;         // no stroke before this time ...
  double intro_until = 0.0;     // ... and strokes before this time are played at intro_gain
  double intro_gain = 1.0;
  bool pad = false;             // a tonal pad (three-note chords, slow attack, a new chord every two bars)
  uint32_t seed = 1;
};
// The track; its `beats` are the intended beats from `silence` on (the ones with strokes).
SynthTrack drum_track(const DrumOptions& opts);

}  // namespace meihua::audio
