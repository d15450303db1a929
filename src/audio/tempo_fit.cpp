#include "audio/tempo_fit.h"

#include "core/rhythm/rhythm.h"

#include <algorithm>
#include <cmath>

namespace meihua::audio {

TempoSettings tempo_from_beats(std::span<const double> beats, int beats_per_bar, double tolerance) {
  TempoSettings single;
  single.beats_per_bar = std::clamp(beats_per_bar, 1, kMaxBeatsPerBar);
  if (beats.size() < 2) return single;
  single.first_beat = beats.front();
  const double span = beats.back() - beats.front();
  single.bpm = span > 0.0 ? std::clamp(60.0 * static_cast<double>(beats.size() - 1) / span, kMinBpm, kMaxBpm) : 120.0;
  for (size_t k = 1; k < beats.size(); ++k) {
    if (!(beats[k] > beats[k - 1]) || !std::isfinite(beats[k])) return single;
  }
  TempoSettings out = tempo_through_beats(beats, beats_per_bar, tolerance);
  if (check_tempo(out)) return single;
  return out;
}

}  // namespace meihua::audio
