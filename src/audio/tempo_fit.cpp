#include "audio/tempo_fit.h"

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

  TempoSettings out = single;
  out.changes.clear();
  size_t s = 0;            // the stretch starts at beat s ...
  double t = beats[0];     // ... at this time on the map
  bool first = true;
  while (s + 1 < beats.size()) {
    // Grow the stretch [s, j] while its least-squares period (through (s, t)) keeps every
    // beat within the tolerance.
    double sxx = 0.0, sxy = 0.0, period = 0.0;
    size_t j = s;
    for (size_t k = s + 1; k < beats.size(); ++k) {
      const double x = static_cast<double>(k - s), y = beats[k] - t;
      const double p = (sxy + x * y) / (sxx + x * x);
      bool fits = p > 0.0;
      for (size_t m = s + 1; fits && m <= k; ++m) {
        fits = std::fabs(t + static_cast<double>(m - s) * p - beats[m]) <= tolerance;
      }
      const double bpm = 60.0 / p;
      if (k > s + 1 && (!fits || bpm < kMinBpm || bpm > kMaxBpm)) break;
      sxx += x * x;
      sxy += x * y;
      period = p;
      j = k;
    }
    const double bpm = std::clamp(60.0 / period, kMinBpm, kMaxBpm);
    if (first) {
      out.bpm = bpm;
      first = false;
    } else if (bpm != (out.changes.empty() ? out.bpm : out.changes.back().bpm)) {
      out.changes.push_back({static_cast<double>(s), bpm});
    }
    t += static_cast<double>(j - s) * 60.0 / bpm;
    s = j;
  }
  if (check_tempo(out)) return single;
  return out;
}

}  // namespace meihua::audio
