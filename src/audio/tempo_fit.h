// meihua audio: a tempo map from tracked beats, so a routine can be timed to a drum
// recording (the editor's "use these beats", the command line's fitting to the drum).
#pragma once

#include "core/rhythm/tempo.h"

#include <span>

namespace meihua::audio {

// A tempo map whose beat k lands within `tolerance` seconds of beats[k] for every k:
// beat 0 at beats[0], the fewest tempo changes a greedy left-to-right pass needs (each
// stretch of beats gets the one tempo that fits it best by least squares, continuing from
// where the previous stretch ended, and is made as long as that tempo keeps every beat
// within the tolerance). `beats` must be increasing, at least two of them, with tempi in
// [kMinBpm, kMaxBpm]; otherwise, or with more changes than a tempo map holds, the result
// is a single tempo from the first to the last beat.
TempoSettings tempo_from_beats(std::span<const double> beats, int beats_per_bar = 4, double tolerance = 0.005);

}  // namespace meihua::audio
