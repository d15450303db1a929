#include "audio/beats.h"

#include <aubio/aubio.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <deque>
#include <memory>

namespace meihua::audio {
namespace {

constexpr double kTwoPi = 6.283185307179586;

struct AubioOnsetDeleter {
  void operator()(aubio_onset_t* o) const { del_aubio_onset(o); }
};
struct FvecDeleter {
  void operator()(fvec_t* v) const { del_fvec(v); }
};

// Places a hit found near sample `guess` on the waveform: see beats.h, step 1. Returns
// false when there is no rise there.
bool refine_onset(const std::vector<float>& s, int rate, int64_t guess, Onset& out) {
  const int64_t n = static_cast<int64_t>(s.size());
  const int64_t before = rate * 30 / 1000, after = rate * 30 / 1000;
  const int64_t peak_lo = std::max<int64_t>(0, guess - rate * 20 / 1000);
  const int64_t peak_hi = std::min<int64_t>(n, guess + after);
  if (peak_hi <= peak_lo) return false;
  int64_t peak = peak_lo;
  for (int64_t i = peak_lo; i < peak_hi; ++i) {
    if (std::fabs(s[static_cast<size_t>(i)]) > std::fabs(s[static_cast<size_t>(peak)])) peak = i;
  }
  const float peak_level = std::fabs(s[static_cast<size_t>(peak)]);
  // The quietest point before the peak: the minimum over m of the level (max |x| over the
  // 5 ms ending at m), for m in the 30 ms before the peak. A sliding-window maximum.
  const int64_t w = std::max<int64_t>(1, rate * 5 / 1000);
  const int64_t from = std::max<int64_t>(0, peak - before);
  std::deque<int64_t> window;  // indices with decreasing |x|
  float quiet = peak_level;
  int64_t quiet_at = from;
  for (int64_t m = std::max<int64_t>(0, from - w); m <= peak; ++m) {
    const float v = std::fabs(s[static_cast<size_t>(m)]);
    while (!window.empty() && std::fabs(s[static_cast<size_t>(window.back())]) <= v) window.pop_back();
    window.push_back(m);
    while (window.front() <= m - w) window.pop_front();
    if (m >= from) {
      const float level = std::fabs(s[static_cast<size_t>(window.front())]);
      if (level < quiet) {
        quiet = level;
        quiet_at = m;
      }
    }
  }
  const float rise = peak_level - quiet;
  if (!(rise > 0.0f)) return false;
  const float threshold = quiet + 0.25f * rise;
  for (int64_t i = quiet_at; i <= peak; ++i) {
    if (std::fabs(s[static_cast<size_t>(i)]) >= threshold) {
      out.time = static_cast<double>(i) / rate;
      out.strength = rise;
      return true;
    }
  }
  return false;
}

double percentile(std::vector<float> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

struct Grid {
  double period = 0.0;
  double phase = 0.0;  // time of beat index 0
};

// Least-squares line t = a + b k through (k, t).
bool fit_line(const std::vector<std::pair<double, double>>& kt, double& a, double& b) {
  const double n = static_cast<double>(kt.size());
  if (kt.size() < 2) return false;
  double sk = 0, st = 0;
  for (const auto& [k, t] : kt) {
    sk += k;
    st += t;
  }
  const double mk = sk / n, mt = st / n;
  double skk = 0, skt = 0;
  for (const auto& [k, t] : kt) {
    skk += (k - mk) * (k - mk);
    skt += (k - mk) * (t - mt);
  }
  if (skk <= 0.0) return false;
  b = skt / skk;
  a = mt - b * mk;
  return std::isfinite(a) && std::isfinite(b) && b > 0.0;
}

// Strong onsets within `tolerance` (fraction of a period) of the grid: (beat index, time).
std::vector<std::pair<double, double>> matched(const std::vector<Onset>& onsets, float strong, const Grid& g,
                                               double tolerance) {
  std::vector<std::pair<double, double>> out;
  for (const Onset& o : onsets) {
    if (o.strength < strong) continue;
    const double k = std::round((o.time - g.phase) / g.period);
    if (std::fabs(o.time - g.phase - k * g.period) <= tolerance * g.period) {
      // One onset per beat: keep the one nearest the grid.
      if (!out.empty() && out.back().first == k) {
        if (std::fabs(o.time - g.phase - k * g.period) < std::fabs(out.back().second - g.phase - k * g.period)) {
          out.back().second = o.time;
        }
        continue;
      }
      out.emplace_back(k, o.time);
    }
  }
  return out;
}


// A beat found by following: its time, whether a strong onset is on it, and how far that
// onset was from where the beat was expected.
struct Tracked {
  double time = 0.0;
  bool hit = false;
  double residual = 0.0;
};

// Follows the beat from `anchor` (a matched onset) in `direction` (+1 later, -1 earlier)
// until `stop`: each next beat is expected one local period on (the least-squares period
// of the last 16 hit beats, or `period` while there are fewer than 4) and takes the strong
// onset nearest to that within 10 % of a period, if there is one. The first element is the
// anchor.
std::vector<Tracked> follow(const std::vector<const Onset*>& strong, double anchor, double period, int direction,
                            double stop) {
  std::vector<Tracked> out{{anchor, true, 0.0}};
  std::vector<std::pair<double, double>> recent;  // (index, time) of the hit beats
  recent.emplace_back(0.0, anchor);
  for (int i = 1; i < 100000; ++i) {
    double local = period;
    if (recent.size() >= 4) {
      const size_t from = recent.size() > 16 ? recent.size() - 16 : 0;
      const std::vector<std::pair<double, double>> last(recent.begin() + static_cast<std::ptrdiff_t>(from), recent.end());
      double a = 0, b = 0;
      if (fit_line(last, a, b) && std::fabs(b / period - 1.0) < 0.2) local = b;
    }
    const double expected = out.back().time + direction * local;
    if (direction > 0 ? expected > stop : expected < stop) break;
    const auto it = std::lower_bound(strong.begin(), strong.end(), expected - 0.1 * local,
                                     [](const Onset* o, double t) { return o->time < t; });
    const Onset* nearest = nullptr;
    for (auto j = it; j != strong.end() && (*j)->time <= expected + 0.1 * local; ++j) {
      if (!nearest || std::fabs((*j)->time - expected) < std::fabs(nearest->time - expected)) nearest = *j;
    }
    Tracked t;
    t.time = nearest ? nearest->time : expected;
    t.hit = nearest != nullptr;
    t.residual = nearest ? nearest->time - expected : 0.0;
    out.push_back(t);
    if (t.hit) recent.emplace_back(static_cast<double>(i * direction), t.time);
  }
  return out;
}

}  // namespace

std::vector<Onset> detect_onsets(const DecodedAudio& audio) {
  std::vector<Onset> onsets;
  if (audio.sample_rate <= 0 || audio.samples.empty()) return onsets;
  const uint_t hop = 256, window = 1024;
  std::unique_ptr<aubio_onset_t, AubioOnsetDeleter> detector(
      new_aubio_onset("specflux", window, hop, static_cast<uint_t>(audio.sample_rate)));
  std::unique_ptr<fvec_t, FvecDeleter> in(new_fvec(hop)), out(new_fvec(1));
  if (!detector || !in || !out) return onsets;
  aubio_onset_set_threshold(detector.get(), 0.2f);
  aubio_onset_set_minioi_ms(detector.get(), 40.0f);
  aubio_onset_set_silence(detector.get(), -60.0f);
  const std::vector<float>& s = audio.samples;
  std::vector<int64_t> guesses;
  for (size_t pos = 0; pos < s.size(); pos += hop) {
    for (uint_t i = 0; i < hop; ++i) in->data[i] = pos + i < s.size() ? s[pos + i] : 0.0f;
    aubio_onset_do(detector.get(), in.get(), out.get());
    if (out->data[0] != 0.0f) guesses.push_back(static_cast<int64_t>(aubio_onset_get_last(detector.get())));
  }
  for (int64_t g : guesses) {
    Onset o;
    if (!refine_onset(s, audio.sample_rate, g, o)) continue;
    // Two guesses that land on one hit: keep one.
    if (!onsets.empty() && o.time - onsets.back().time < 0.02) {
      if (o.strength > onsets.back().strength) onsets.back() = o;
      continue;
    }
    if (!onsets.empty() && o.time < onsets.back().time) continue;
    onsets.push_back(o);
  }
  return onsets;
}

BeatTracking track_beats_from_onsets(const std::vector<Onset>& onsets, double duration, const BeatOptions& options) {
  BeatTracking out;
  if (onsets.size() < kMinOnsets) {
    out.error = "found " + std::to_string(onsets.size()) + " onsets, too few for a tempo (at least " +
                std::to_string(kMinOnsets) + " are needed)";
    return out;
  }
  if (!(options.min_bpm > 0.0) || !(options.max_bpm > options.min_bpm)) {
    out.error = "the tempo range must satisfy 0 < min_bpm < max_bpm";
    return out;
  }
  std::vector<float> strengths;
  for (const Onset& o : onsets) strengths.push_back(o.strength);
  const float strong = static_cast<float>(0.5 * percentile(strengths, 0.9));
  const double t_first = onsets.front().time, t_last = onsets.back().time;

  // Step 2: score every tempo.
  Grid best;
  double best_score = -1e300;
  std::vector<float> hit;
  for (double bpm = options.min_bpm; bpm <= options.max_bpm + 1e-9; bpm += 0.05) {
    const double period = 60.0 / bpm;
    std::complex<double> sum = 0.0;
    for (const Onset& o : onsets) sum += static_cast<double>(o.strength) * std::polar(1.0, kTwoPi * o.time / period);
    const double phase = std::arg(sum) / kTwoPi * period;  // grid times: phase + k period
    const double k0 = std::floor((t_first - phase) / period - 0.5);
    const double k1 = std::ceil((t_last - phase) / period + 0.5);
    hit.assign(static_cast<size_t>(k1 - k0) + 1, 0.0f);
    for (const Onset& o : onsets) {
      const double k = std::round((o.time - phase) / period);
      if (std::fabs(o.time - phase - k * period) <= 0.1 * period) {
        float& h = hit[static_cast<size_t>(k - k0)];
        h = std::max(h, o.strength);
      }
    }
    // Only the grid points within the onsets' span count.
    double score = 0.0;
    for (size_t i = 0; i < hit.size(); ++i) {
      const double t = phase + (k0 + static_cast<double>(i)) * period;
      if (t < t_first - 0.1 * period || t > t_last + 0.1 * period) continue;
      score += hit[i] - strong;
    }
    if (score > best_score) {
      best_score = score;
      best = {period, phase};
    }
  }

  // Step 3: least squares, twice, tightening the match.
  for (double tolerance : {0.1, 0.05}) {
    const auto kt = matched(onsets, strong, best, tolerance);
    double a = 0, b = 0;
    if (!fit_line(kt, a, b)) break;
    best = {b, a};
  }
  const auto kt = matched(onsets, strong, best, 0.05);
  if (kt.size() < kMinOnsets / 2) {
    out.error = "no regular beat: only " + std::to_string(kt.size()) + " strong onsets fall on a grid";
    return out;
  }

  // Step 4: follow the beat from the middle of the grid's matches outwards.
  std::vector<const Onset*> strong_onsets;
  for (const Onset& o : onsets) {
    if (o.strength >= strong) strong_onsets.push_back(&o);
  }
  const double end_time = t_last + 0.1 * best.period, start_time = t_first - 0.1 * best.period;
  std::vector<Tracked> forward = follow(strong_onsets, kt[kt.size() / 2].second, best.period, +1, end_time);
  std::vector<Tracked> backward = follow(strong_onsets, kt[kt.size() / 2].second, best.period, -1, start_time);
  std::vector<Tracked> beats(backward.rbegin(), backward.rend());
  beats.insert(beats.end(), forward.begin() + 1, forward.end());  // both start at the anchor
  // Drop unmatched beats at the two ends (before the first and after the last hit).
  while (!beats.empty() && !beats.front().hit) beats.erase(beats.begin());
  while (!beats.empty() && !beats.back().hit) beats.pop_back();
  // Unmatched beats in between: on the line between their matched neighbours.
  for (size_t i = 0; i < beats.size(); ++i) {
    if (beats[i].hit) continue;
    size_t j = i;
    while (!beats[j].hit) ++j;
    const Tracked& a = beats[i - 1];
    const Tracked& b = beats[j];
    for (size_t m = i; m < j; ++m) {
      beats[m].time = a.time + (b.time - a.time) * static_cast<double>(m - (i - 1)) / static_cast<double>(j - (i - 1));
    }
    i = j;
  }
  std::vector<std::pair<double, double>> line;
  double rss = 0.0;
  size_t hits = 0;
  for (size_t i = 0; i < beats.size(); ++i) {
    if (!beats[i].hit) continue;
    line.emplace_back(static_cast<double>(i), beats[i].time);
    rss += beats[i].residual * beats[i].residual;
    ++hits;
  }
  double a = 0.0, b = best.period;
  if (!fit_line(line, a, b)) b = best.period;
  BeatResult r;
  r.bpm = 60.0 / b;
  r.onset_count = onsets.size();
  for (const Tracked& t : beats) {
    if (t.time >= 0.0 && t.time <= duration) r.beats.push_back(t.time);
  }
  if (r.beats.empty()) {
    out.error = "no beat inside the audio";
    return out;
  }
  r.offset = r.beats.front();
  const double rms = hits ? std::sqrt(rss / static_cast<double>(hits)) : best.period;
  const double coverage = static_cast<double>(hits) / static_cast<double>(beats.size());
  r.confidence = std::clamp(coverage * (1.0 - rms / (0.05 * b)), 0.0, 1.0);
  out.result = std::move(r);
  return out;
}

BeatTracking track_beats(const DecodedAudio& audio, const BeatOptions& options) {
  return track_beats_from_onsets(detect_onsets(audio), audio.duration(), options);
}

}  // namespace meihua::audio
