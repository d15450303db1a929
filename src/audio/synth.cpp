#include "audio/synth.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace meihua::audio {
namespace {

constexpr double kTwoPi = 6.283185307179586;

// A small deterministic noise source (xorshift), uniform in [-1, 1].
struct Noise {
  uint32_t state = 0x9E3779B9u;
  float next() {
    state ^= state << 13;
    state ^= state >> 17;
    state ^= state << 5;
    return static_cast<float>(state) / 2147483648.0f - 1.0f;
  }
};

void add_noise(std::vector<float>& s, float level, uint32_t seed) {
  Noise n{seed};
  for (float& v : s) v += level * n.next();
}

// Adds `length` seconds of f(t) (t from 0 at the hit) starting at `at` seconds.
template <typename F>
void add_hit(std::vector<float>& s, int rate, double at, double length, F&& f) {
  const auto start = static_cast<int64_t>(std::ceil(at * rate));
  const auto end = std::min<int64_t>(static_cast<int64_t>(s.size()), start + static_cast<int64_t>(length * rate));
  for (int64_t i = std::max<int64_t>(start, 0); i < end; ++i) {
    s[static_cast<size_t>(i)] += static_cast<float>(f(static_cast<double>(i) / rate - at));
  }
}

std::vector<double> beat_times(double bpm, double first_beat, double seconds) {
  std::vector<double> beats;
  const double period = 60.0 / bpm;
  for (int64_t k = static_cast<int64_t>(std::ceil(-first_beat / period));; ++k) {
    const double t = first_beat + static_cast<double>(k) * period;
    if (t >= seconds - 0.05) break;
    beats.push_back(t);
  }
  return beats;
}

// Silence `seconds` long with the beats of `bpm` from `first_beat` marked.
SynthTrack silent_track(double bpm, double first_beat, double seconds, int sample_rate) {
  SynthTrack out;
  out.sample_rate = sample_rate;
  out.samples.assign(static_cast<size_t>(seconds * sample_rate), 0.0f);
  out.beats = beat_times(bpm, first_beat, seconds);
  return out;
}

// Where beat `t` falls in its bar: 0 for the downbeat, up to beats_per_bar - 1; and which
// bar (negative before first_beat).
struct BarPosition {
  int64_t in_bar, bar;
};
BarPosition bar_position(double t, double first_beat, double period, int beats_per_bar) {
  const auto index = static_cast<int64_t>(std::llround((t - first_beat) / period));
  const int64_t in_bar = ((index % beats_per_bar) + beats_per_bar) % beats_per_bar;
  return {in_bar, (index - in_bar) / beats_per_bar};
}

}  // namespace

SynthTrack click_track(double bpm, double first_beat, double seconds, int sample_rate, int beats_per_bar) {
  SynthTrack out = silent_track(bpm, first_beat, seconds, sample_rate);
  const double period = 60.0 / bpm;
  for (double t : out.beats) {
    const bool downbeat = bar_position(t, first_beat, period, beats_per_bar).in_bar == 0;
    const double freq = downbeat ? 2600.0 : 2000.0, amp = downbeat ? 0.8 : 0.6;
    add_hit(out.samples, sample_rate, t, 0.02, [&](double u) {
      return amp * std::sin(kTwoPi * freq * u) * std::exp(-u / 0.003);
    });
  }
  add_noise(out.samples, 0.001f, 12345u);
  return out;
}

SynthTrack drum_pattern(double bpm, double first_beat, double seconds, int sample_rate, int beats_per_bar) {
  SynthTrack out = silent_track(bpm, first_beat, seconds, sample_rate);
  const double period = 60.0 / bpm;
  Noise hiss{777u};
  // A low drum: a falling 120 -> 60 Hz tone with a 2 ms noisy attack.
  auto drum = [&](double amp) {
    return [amp, &hiss](double u) {
      const double f0 = 60.0, f1 = 60.0, tau_f = 0.03;
      const double phase = kTwoPi * (f0 * u + f1 * tau_f * (1.0 - std::exp(-u / tau_f)));
      const double body = std::sin(phase) * std::exp(-u / 0.12);
      const double attack = hiss.next() * std::exp(-u / 0.002);
      return amp * (0.8 * body + 0.5 * attack);
    };
  };
  // A cymbal tick: bright noise, fast decay.
  auto tick = [&](double amp) {
    return [amp, &hiss](double u) { return amp * hiss.next() * std::exp(-u / 0.015); };
  };
  for (double t : out.beats) {
    const auto [in_bar, bar] = bar_position(t, first_beat, period, beats_per_bar);
    add_hit(out.samples, sample_rate, t, 0.5, drum(in_bar == 0 ? 1.0 : 0.7));
    add_hit(out.samples, sample_rate, t + period / 2, 0.1, tick(0.3));
    if (in_bar == beats_per_bar - 1 && bar % 2 == 1) {
      for (int r = 1; r <= 3; ++r) {
        if (r == 2) continue;  // the off-beat tick already sits at the half
        add_hit(out.samples, sample_rate, t + period * r / 4, 0.2, drum(0.35));
      }
    }
  }
  add_noise(out.samples, 0.003f, 4242u);
  float peak = 0.0f;
  for (float v : out.samples) peak = std::max(peak, std::fabs(v));
  if (peak > 0.99f) {
    for (float& v : out.samples) v *= 0.99f / peak;
  }
  return out;
}

}  // namespace meihua::audio
