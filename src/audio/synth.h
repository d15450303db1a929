// meihua audio: synthetic drum tracks with known beats, for the beat tracker's tests and
// benchmark (and to try `meihua beats` without a recording). Deterministic: the same
// arguments give the same samples.
#pragma once

#include <vector>

namespace meihua::audio {

struct SynthTrack {
  std::vector<float> samples;  // mono, in [-1, 1]
  int sample_rate = 44100;
  std::vector<double> beats;   // the true beat times, seconds
};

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

}  // namespace meihua::audio
