// meihua audio: the tempo and the beats of a drum recording.
//
// How (docs/design.md, "Beat tracking", says why):
//  1. The onset signal: the audio, averaged down to about 11 kHz, is cut into 23 ms
//     Hann windows every 5.8 ms (aubio's phase vocoder); the onset strength of a frame is
//     the spectral flux, the sum over the bins of the rise of log(1 + 10 |X|). It is made
//     adaptive: the local mean (over 1 s) is taken off and the result divided by the
//     local spread (over 4 s), so a quiet intro counts as much as the loud part; a floor
//     on the spread keeps silence silent. Decoding is streamed: the samples are not
//     kept, only this signal and a 0.7 ms peak envelope for step 5.
//  2. The beat level: the autocorrelation of the onset signal over 8 s windows, each
//     period scored as A(P) + A(2P)/2 + A(4P)/4 (its metrical levels above reinforce it)
//     under a log-Gaussian tempo prior (centred on 110 BPM, 0.9 octave wide), summed over
//     the windows. The best period wins; half and double it are weighed against it, and
//     the confidence falls when one of them is nearly as strong.
//  3. The local tempo: in each window the best period within a factor 1.3 of the global
//     one, chosen by a Viterbi path over the windows that pays for every change of
//     tempo; so a drift or a ramp is followed without jumping between metrical levels.
//  4. The beats: dynamic programming over the onset signal (Ellis 2007) with that
//     time-varying period: the best chain of beats, each on strong onsets and about one
//     local period after the one before (a cost of the squared log of the ratio).
//  5. Each beat is placed where the waveform's stroke starts: the steepest rise of the
//     peak envelope (0.7 ms steps) within 25 ms, at the step where it first passes a
//     quarter of the rise; then the beat times are smoothed by a local quadratic fit over
//     9 beats, so a live drummer's jitter leaves the intended beat. Beats before the first
//     and after the last onset are not reported.
//  Confidence = (how far the best beat level is ahead of its half, double, 2/3 and 3/2)
//  * (the share of beats on an onset and one local period from their neighbours).
#pragma once

#include "audio/decode.h"

#include <string>
#include <vector>

namespace meihua::audio {

struct Onset {
  double time = 0.0;      // seconds
  float strength = 0.0f;  // the onset's strength (for detected onsets: its rise on the onset signal)
};

struct BeatOptions {
  double min_bpm = 50.0;
  double max_bpm = 220.0;
};

struct BeatResult {
  double bpm = 0.0;            // the least-squares tempo through all the beats
  double confidence = 0.0;     // 0 (no regular beat, or the beat level in doubt) .. 1
  double offset = 0.0;         // the first beat's time, seconds (= beats.front())
  std::vector<double> beats;   // seconds, increasing
  size_t onset_count = 0;
  // The beat level's competitors: the strength of half and double the tempo relative to
  // the chosen one (1 = as strong).
  double half_tempo_strength = 0.0, double_tempo_strength = 0.0;
};

// Needs at least kMinOnsets onsets; otherwise `error` says why and the result is empty.
constexpr size_t kMinOnsets = 8;
struct BeatTracking {
  std::optional<BeatResult> result;
  std::optional<Error> error;
};
BeatTracking track_beats(const DecodedAudio& audio, const BeatOptions& options = {});
// The same, decoding the file block by block without keeping its samples. `info`, when
// given, receives what the file holds; decoding errors are returned in `error`.
BeatTracking track_beats_file(const std::string& path, const BeatOptions& options = {}, AudioInfo* info = nullptr,
                              double* duration = nullptr);
// The same from onsets already found (exposed for tests): the onset signal is their
// impulses.
BeatTracking track_beats_from_onsets(const std::vector<Onset>& onsets, double duration,
                                     const BeatOptions& options = {});
// The onsets of the audio (the peaks of the onset signal), in time order.
std::vector<Onset> detect_onsets(const DecodedAudio& audio);

// aubio's own tempo tracker ("default" method, 1024-sample windows, 512-sample hops), for
// comparison: its beats, its last BPM and confidence. `track_beats_aubio_file` checks the
// file as decode_audio_file does, then reads it through aubio's own source, block by
// block.
BeatTracking track_beats_aubio(const DecodedAudio& audio);
BeatTracking track_beats_aubio_file(const std::string& path);

}  // namespace meihua::audio
