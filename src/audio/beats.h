// meihua audio: the tempo and the beats of a drum recording.
//
// How (see track_beats):
//  1. Onsets: aubio's onset detector (spectral flux, 256-sample hops) finds
//     candidate hits. Each is then placed to the sample on the waveform itself: the first
//     sample, after the quietest point of the 30 ms before the hit's peak, whose level
//     rises a quarter of the way from that quiet level to the peak. The rise (peak minus
//     quiet level) is the hit's strength.
//  2. The beat level: for every tempo from min_bpm to max_bpm in 0.05 BPM steps, a grid of
//     that period is laid at the phase of the strength-weighted circular mean of the
//     onsets, and scored as the sum, over its grid points, of (strongest onset within
//     10 % of a period) minus a threshold of half the 90th-percentile strength. The beat
//     is therefore the fastest pulse whose every point carries a strong hit: halving the
//     period adds empty or weak points that cost more than they bring, doubling it drops
//     strong hits. This separates accented beats from soft off-beats and rolls.
//  3. The grid: the strong onsets within 10 %, then 5 %, of a period of the best grid
//     are fitted by least squares to t = offset + k * period (k the beat index). That
//     sets the BPM; aubio's own tempo tracker is not used, as it quantises to its hops.
//  4. The beats: from the matched onset in the middle, the beat is followed outwards one
//     beat at a time: the next beat is expected one local period on (the least-squares
//     period of the last 16 beats that had a hit) and takes the strong onset nearest to
//     that within 10 % of a period; a beat with no hit lies on the line between its hit
//     neighbours. So a live drummer's drift is followed, and the reported BPM is the
//     least-squares slope through all the beats that had a hit. Beats before the first
//     and after the last hit are not reported.
//  Confidence = (fraction of beats with a hit) * (1 - RMS distance of the hits from where
//  they were expected / 5 % of a period), clamped to [0, 1].
#pragma once

#include "audio/decode.h"

#include <string>
#include <vector>

namespace meihua::audio {

struct Onset {
  double time = 0.0;      // seconds
  float strength = 0.0f;  // the rise of the level at the hit (linear amplitude)
};

// The onsets of the audio, in time order.
std::vector<Onset> detect_onsets(const DecodedAudio& audio);

struct BeatOptions {
  double min_bpm = 50.0;
  double max_bpm = 220.0;
};

struct BeatResult {
  double bpm = 0.0;
  double confidence = 0.0;     // 0 (no regular beat) .. 1 (every beat hit, exactly on a grid)
  double offset = 0.0;         // the first beat's time, seconds (= beats.front())
  std::vector<double> beats;   // seconds, increasing
  size_t onset_count = 0;
};

// Needs at least kMinOnsets onsets; otherwise `error` says why and the result is empty.
constexpr size_t kMinOnsets = 8;
struct BeatTracking {
  std::optional<BeatResult> result;
  std::optional<Error> error;
};
BeatTracking track_beats(const DecodedAudio& audio, const BeatOptions& options = {});
// The same from onsets already found (exposed for tests).
BeatTracking track_beats_from_onsets(const std::vector<Onset>& onsets, double duration,
                                     const BeatOptions& options = {});

}  // namespace meihua::audio
