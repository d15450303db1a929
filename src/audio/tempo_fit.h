// meihua audio: a tempo map from tracked beats, so a routine can be timed to a drum
// recording (the editor's "use these beats", the command line's fitting to the drum).
#pragma once

#include "core/rhythm/tempo.h"

#include <span>

namespace meihua::audio {

// A tempo map whose beat k lands within `tolerance` seconds of beats[k] for every k:
// beat 0 at beats[0], and the fewest tempo changes a left-to-right pass needs
// (tempo_through_beats: each stretch of beats at one tempo that keeps them all within the
// tolerance, ending as near the drum's beat as it can). A steady drum is one tempo; a
// ramp, changes where it ramps. `beats` must be increasing, at least two of them, with
// tempi in [kMinBpm, kMaxBpm]; otherwise, or with more changes than a tempo map holds,
// the result is a single tempo from the first to the last beat.
TempoSettings tempo_from_beats(std::span<const double> beats, int beats_per_bar = 4, double tolerance = 0.005);

}  // namespace meihua::audio
