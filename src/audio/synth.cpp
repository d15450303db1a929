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

std::vector<double> steady_beats(double bpm, double first_beat, double seconds) {
  return beat_times(bpm, first_beat, seconds);
}

std::vector<double> ramp_beats(double bpm0, double bpm1, double first_beat, double ramp_from, double ramp_to,
                               double seconds) {
  // The beat phase grows at bpm(t) / 60: integrated in small steps, a beat where it
  // passes a whole number.
  std::vector<double> beats;
  const double dt = 1e-4;
  double phase = 0.0;
  beats.push_back(first_beat);
  for (double t = first_beat; t < seconds - 0.05; t += dt) {
    auto bpm = [&](double u) {
      if (u <= ramp_from) return bpm0;
      if (u >= ramp_to) return bpm1;
      return bpm0 + (bpm1 - bpm0) * (u - ramp_from) / (ramp_to - ramp_from);
    };
    const double step = 0.5 * (bpm(t) + bpm(t + dt)) / 60.0 * dt;
    if (std::floor(phase + step) > std::floor(phase)) {
      const double frac = (std::floor(phase + step) - phase) / step;
      if (t + frac * dt < seconds - 0.05) beats.push_back(t + frac * dt);
    }
    phase += step;
  }
  return beats;
}

std::vector<double> drifting_beats(double bpm, double drift, double period, double first_beat, double seconds) {
  std::vector<double> beats;
  const double dt = 1e-4;
  double phase = 0.0;
  beats.push_back(first_beat);
  for (double t = first_beat; t < seconds - 0.05; t += dt) {
    const double step = bpm * (1.0 + drift * std::sin(kTwoPi * (t + 0.5 * dt) / period)) / 60.0 * dt;
    if (std::floor(phase + step) > std::floor(phase)) {
      const double frac = (std::floor(phase + step) - phase) / step;
      if (t + frac * dt < seconds - 0.05) beats.push_back(t + frac * dt);
    }
    phase += step;
  }
  return beats;
}

SynthTrack drum_track(const DrumOptions& opts) {
  SynthTrack out;
  out.sample_rate = opts.sample_rate;
  out.samples.assign(static_cast<size_t>(opts.seconds * opts.sample_rate), 0.0f);
  const int rate = opts.sample_rate;
  std::vector<float>& s = out.samples;
  Noise hiss{opts.seed * 2654435761u + 17u};
  Noise jitter{opts.seed * 40503u + 99u};
  // A normal deviate (Box-Muller on the uniform source).
  auto normal = [&] {
    const double u1 = 0.5 * (jitter.next() + 1.0f) * 0.999 + 0.0005, u2 = 0.5 * (jitter.next() + 1.0f);
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(kTwoPi * u2);
  };
  auto gain_at = [&](double t) { return t < opts.intro_until ? opts.intro_gain : 1.0; };
  // Instruments: f(u) for u seconds after the stroke.
  auto big_drum = [&](double amp) {
    return [amp, &hiss](double u) {
      const double phase = kTwoPi * (75.0 * u + 60.0 * 0.02 * (1.0 - std::exp(-u / 0.02)));
      const double body = std::sin(phase) * std::exp(-u / 0.18);
      const double skin = std::sin(kTwoPi * 310.0 * u) * std::exp(-u / 0.03);
      const double slap = hiss.next() * std::exp(-u / 0.004);
      return amp * (0.7 * body + 0.25 * skin + 0.45 * slap);
    };
  };
  auto kick = [&](double amp) {
    return [amp, &hiss](double u) {
      const double phase = kTwoPi * (55.0 * u + 90.0 * 0.015 * (1.0 - std::exp(-u / 0.015)));
      return amp * (0.9 * std::sin(phase) * std::exp(-u / 0.15) + 0.3 * hiss.next() * std::exp(-u / 0.002));
    };
  };
  auto snare = [&](double amp) {
    return [amp, &hiss](double u) {
      return amp * (0.4 * std::sin(kTwoPi * 190.0 * u) * std::exp(-u / 0.05) + 0.6 * hiss.next() * std::exp(-u / 0.06));
    };
  };
  auto hat = [&](double amp) {
    return [amp, &hiss](double u) { return amp * hiss.next() * std::exp(-u / 0.012); };
  };
  // Cymbals: noise with a few inharmonic partials, ringing for `decay` seconds.
  auto cymbal = [&](double amp, double decay) {
    return [amp, decay, &hiss](double u) {
      double ring = 0.0;
      for (double f : {523.0, 787.0, 1213.0, 1879.0, 2731.0}) ring += std::sin(kTwoPi * f * u);
      return amp * (0.6 * hiss.next() + 0.08 * ring) * std::exp(-u / decay) * (1.0 - std::exp(-u / 0.0007));
    };
  };
  const std::vector<double>& beats = opts.beats;
  const int bpb = std::max(1, opts.beats_per_bar);
  for (size_t i = 0; i < beats.size(); ++i) {
    const double intended = beats[i];
    if (intended < opts.silence) continue;
    out.beats.push_back(intended);
    const double t = intended + (opts.jitter_ms > 0.0 ? opts.jitter_ms * 1e-3 * normal() : 0.0);
    const double period = i + 1 < beats.size() ? beats[i + 1] - beats[i] : (i > 0 ? beats[i] - beats[i - 1] : 0.5);
    const int in_bar = static_cast<int>(i % static_cast<size_t>(bpb));
    const size_t bar = i / static_cast<size_t>(bpb);
    const double g = gain_at(t);
    if (opts.style == DrumStyle::lion_dance) {
      const bool accent = in_bar == 0 || in_bar == 2;
      add_hit(s, rate, t, 0.8, big_drum(g * (accent ? 1.0 : 0.45)));
      add_hit(s, rate, t + period / 2, 0.5, cymbal(g * 0.3, 0.12));
      if (in_bar == 0 && bar % 4 == 0) add_hit(s, rate, t, 2.0, cymbal(g * 0.5, 0.6));
      if (bar % 4 == 3 && in_bar >= bpb - 2) {
        for (int r = 1; r <= 3; ++r) add_hit(s, rate, t + period * r / 4, 0.3, big_drum(g * 0.3));
      }
    } else {
      if (in_bar % 2 == 0) add_hit(s, rate, t, 0.5, kick(g * 0.9));
      if (in_bar == 2) add_hit(s, rate, t + period / 2, 0.5, kick(g * 0.6));
      if (in_bar % 2 == 1) add_hit(s, rate, t, 0.4, snare(g * 0.8));
      add_hit(s, rate, t, 0.1, hat(g * 0.25));
      add_hit(s, rate, t + period / 2, 0.1, hat(g * 0.18));
    }
  }
  if (opts.pad && !out.beats.empty()) {
    // Chords (A minor, F, C, G) two bars each, every note with a 0.3 s attack and release.
    const double chords[4][3] = {{220.0, 261.63, 329.63}, {174.61, 220.0, 261.63}, {261.63, 329.63, 392.0},
                                 {196.0, 246.94, 293.66}};
    const size_t step = static_cast<size_t>(2 * bpb);
    for (size_t i = 0, c = 0; i < beats.size(); i += step, ++c) {
      if (beats[i] < opts.silence) continue;
      const double t0 = beats[i];
      const double t1 = i + step < beats.size() ? beats[i + step] : opts.seconds;
      const double len = t1 - t0 + 0.3, g = gain_at(t0) * 0.12;
      for (double f : chords[c % 4]) {
        add_hit(s, rate, t0, len, [=](double u) {
          const double env = std::min({1.0, u / 0.3, (len - u) / 0.3});
          return g * env * std::sin(kTwoPi * f * u + 0.3 * std::sin(kTwoPi * 5.0 * u));
        });
      }
    }
  }
  add_noise(s, 0.0005f, opts.seed + 4243u);
  float peak = 0.0f;
  for (float v : s) peak = std::max(peak, std::fabs(v));
  if (peak > 0.99f) {
    for (float& v : s) v *= 0.99f / peak;
  }
  return out;
}

DecodedAudio as_decoded_audio(const SynthTrack& track) {
  DecodedAudio a;
  a.samples = track.samples;
  a.sample_rate = track.sample_rate;
  a.channels = 1;
  a.format = "WAV";
  return a;
}

}  // namespace meihua::audio
