#include "audio/beats.h"

#include <aubio/aubio.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace meihua::audio {
namespace {

struct PvocDeleter {
  void operator()(aubio_pvoc_t* p) const { del_aubio_pvoc(p); }
};
struct FftDeleter {
  void operator()(aubio_fft_t* f) const { del_aubio_fft(f); }
};
struct FvecDeleter {
  void operator()(fvec_t* v) const { del_fvec(v); }
};
struct CvecDeleter {
  void operator()(cvec_t* v) const { del_cvec(v); }
};
struct TempoDeleter {
  void operator()(aubio_tempo_t* t) const { del_aubio_tempo(t); }
};
struct SourceDeleter {
  void operator()(aubio_source_t* s) const { del_aubio_source(s); }
};

constexpr uint_t kWindow = 256;    // decimated samples (23 ms at 11 kHz)
constexpr uint_t kHop = 64;        // decimated samples (5.8 ms)
constexpr int kFineStep = 8;       // decimated samples per peak-envelope value (0.7 ms)
constexpr double kPriorBpm = 120.0;
constexpr double kPriorOctaves = 0.9;
constexpr double kWindowSeconds = 8.0;
constexpr double kWindowHopSeconds = 2.0;

// The onset signal of step 1 and the peak envelope of step 5, built as samples arrive.
struct OnsetSignal {
  double frame_rate = 0.0;     // frames per second
  double frame_delay = 0.0;    // seconds from a frame's start time to where a stroke in it shows
  std::vector<float> flux;     // one per frame: the low band (the drum's body, below 350 Hz)
  std::vector<float> flux_high;  // and the rest (strokes' attacks, snares, cymbals)
  double fine_rate = 0.0;      // peak-envelope values per second (0: none)
  std::vector<uint16_t> fine;  // max |x| of each fine step, 0..1 as 0..65535
  double duration = 0.0;
  // The time of frame n: the centre of its window.
  double frame_time(double n) const { return n / frame_rate + frame_delay; }
};

class OnsetBuilder {
 public:
  explicit OnsetBuilder(int sample_rate)
      : rate_(sample_rate), decimate_(std::max(1, static_cast<int>(std::lround(sample_rate / 11025.0)))) {
    pvoc_.reset(new_aubio_pvoc(kWindow, kHop));
    in_.reset(new_fvec(kHop));
    grain_.reset(new_cvec(kWindow));
    last_.assign(kWindow / 2 + 1, 0.0f);
    const double drate = static_cast<double>(sample_rate) / decimate_;
    signal_.frame_rate = drate / kHop;
    // Frame n holds decimated samples up to (n + 1) * kHop; its window's centre is half
    // a window before.
    signal_.frame_delay = (static_cast<double>(kHop) - 0.5 * kWindow) / drate;
    signal_.fine_rate = drate / kFineStep;
    low_bins_ = static_cast<uint_t>(std::ceil(350.0 / (drate / kWindow)));
  }
  bool ok() const { return pvoc_ && in_ && grain_; }

  void feed(std::span<const float> block) {
    for (float x : block) {
      sum_ += x;
      peak_ = std::max(peak_, std::fabs(x));
      ++total_;
      if (++count_ < decimate_) continue;
      in_->data[filled_++] = sum_ / static_cast<float>(decimate_);
      sum_ = 0.0f;
      count_ = 0;
      if (++fine_count_ == kFineStep) {
        signal_.fine.push_back(static_cast<uint16_t>(std::lround(std::min(1.0f, peak_) * 65535.0f)));
        peak_ = 0.0f;
        fine_count_ = 0;
      }
      if (filled_ == kHop) {
        frame();
        filled_ = 0;
      }
    }
  }

  OnsetSignal finish() {
    signal_.duration = static_cast<double>(total_) / rate_;
    return std::move(signal_);
  }

 private:
  void frame() {
    aubio_pvoc_do(pvoc_.get(), in_.get(), grain_.get());
    float low = 0.0f, high = 0.0f;
    for (uint_t k = 0; k <= kWindow / 2; ++k) {
      const float v = std::log1p(10.0f * grain_->norm[k]);
      (k < low_bins_ ? low : high) += std::max(0.0f, v - last_[k]);
      last_[k] = v;
    }
    signal_.flux.push_back(low);
    signal_.flux_high.push_back(high);
  }

  int rate_;
  int decimate_;
  std::unique_ptr<aubio_pvoc_t, PvocDeleter> pvoc_;
  std::unique_ptr<fvec_t, FvecDeleter> in_;
  std::unique_ptr<cvec_t, CvecDeleter> grain_;
  std::vector<float> last_;
  uint_t low_bins_ = 0;
  OnsetSignal signal_;
  float sum_ = 0.0f, peak_ = 0.0f;
  int count_ = 0, fine_count_ = 0;
  uint_t filled_ = 0;
  int64_t total_ = 0;
};

// Moving average of v over a centred window of 2 * half + 1 (shorter at the ends), from
// a running sum.
void moving_mean(const std::vector<float>& v, size_t half, std::vector<float>& out) {
  const size_t n = v.size();
  out.resize(n);
  double sum = 0.0;
  size_t a = 0, b = 0;  // the window [a, b)
  for (size_t i = 0; i < n; ++i) {
    const size_t want_a = i > half ? i - half : 0, want_b = std::min(n, i + half + 1);
    while (b < want_b) sum += v[b++];
    while (a < want_a) sum -= v[a++];
    out[i] = static_cast<float>(sum / static_cast<double>(b - a));
  }
}

template <typename T>
double percentile(std::vector<T> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

// Step 1's normalisation: (flux - local mean) / local spread, negatives cut.
std::vector<float> normalise(const std::vector<float>& flux, double frame_rate) {
  const size_t n = flux.size();
  std::vector<float> dev, spread;
  moving_mean(flux, static_cast<size_t>(0.5 * frame_rate), dev);
  for (size_t i = 0; i < n; ++i) dev[i] = std::max(0.0f, flux[i] - dev[i]);
  std::vector<float> sq(n);
  for (size_t i = 0; i < n; ++i) sq[i] = dev[i] * dev[i];
  moving_mean(sq, static_cast<size_t>(2.0 * frame_rate), spread);
  sq = {};
  for (float& v : spread) v = std::sqrt(std::max(0.0f, v));
  // The floor: a spread far below the loudest part's is noise, not a quiet drum.
  const float floor = static_cast<float>(std::max(1e-9, 0.02 * percentile(spread, 0.95)));
  for (size_t i = 0; i < n; ++i) dev[i] /= std::max(spread[i], floor);
  return dev;
}

// The onset signal of step 1: the bands normalised each on its own, then added, so a
// stroke with a body (in both) outweighs a cymbal (in the high band only).
std::vector<float> onset_strength(const OnsetSignal& s) {
  std::vector<float> o = normalise(s.flux, s.frame_rate);
  if (s.flux_high.size() == o.size()) {
    const std::vector<float> high = normalise(s.flux_high, s.frame_rate);
    for (size_t i = 0; i < o.size(); ++i) o[i] = (2.0f * o[i] + high[i]) / 3.0f;
  }
  return o;
}

// Peaks of the normalised onset signal: local maxima over +-3 frames above 1 (one local
// spread over the local mean), at least 40 ms apart.
std::vector<size_t> onset_peaks(const std::vector<float>& o, double frame_rate) {
  std::vector<size_t> peaks;
  const size_t gap = static_cast<size_t>(0.04 * frame_rate);
  for (size_t i = 0; i < o.size(); ++i) {
    if (o[i] < 1.0) continue;
    bool top = true;
    for (size_t j = i > 3 ? i - 3 : 0; top && j < std::min(o.size(), i + 4); ++j) top = o[j] < o[i] || (o[j] == o[i] && j >= i);
    if (!top) continue;
    if (!peaks.empty() && i - peaks.back() < gap) {
      if (o[i] > o[peaks.back()]) peaks.back() = i;
      continue;
    }
    peaks.push_back(i);
  }
  return peaks;
}

// The autocorrelation of v[from, from + len) for lags 0..max_lag, through aubio's FFT,
// each lag divided by the number of products it sums.
std::vector<float> autocorrelation(const std::vector<float>& v, size_t from, size_t len, size_t max_lag) {
  uint_t size = 1;
  while (size < 2 * len) size <<= 1;
  std::unique_ptr<aubio_fft_t, FftDeleter> fft(new_aubio_fft(size));
  std::unique_ptr<fvec_t, FvecDeleter> x(new_fvec(size)), y(new_fvec(size));
  std::unique_ptr<cvec_t, CvecDeleter> spectrum(new_cvec(size));
  std::vector<float> out(max_lag + 1, 0.0f);
  if (!fft || !x || !y || !spectrum) return out;
  double mean = 0.0;
  for (size_t i = 0; i < len; ++i) mean += v[from + i];
  mean /= static_cast<double>(len);
  for (uint_t i = 0; i < size; ++i) x->data[i] = i < len ? static_cast<smpl_t>(v[from + i] - mean) : 0.0f;
  aubio_fft_do(fft.get(), x.get(), spectrum.get());
  for (uint_t k = 0; k < spectrum->length; ++k) {
    spectrum->norm[k] = spectrum->norm[k] * spectrum->norm[k];
    spectrum->phas[k] = 0.0f;
  }
  aubio_fft_rdo(fft.get(), spectrum.get(), y.get());
  for (size_t l = 0; l <= max_lag && l < len; ++l) out[l] = static_cast<float>(y->data[l] / static_cast<double>(len - l));
  return out;
}

double log_prior(double bpm) {
  const double octaves = std::log2(bpm / kPriorBpm) / kPriorOctaves;
  return std::exp(-0.5 * octaves * octaves);
}

// A lag's score in one window (step 2), linear interpolation between whole lags.
double at_lag(const std::vector<float>& a, double lag) {
  if (lag < 0.0 || lag >= static_cast<double>(a.size() - 1)) return 0.0;
  const size_t i = static_cast<size_t>(lag);
  const double f = lag - static_cast<double>(i);
  return a[i] * (1.0 - f) + a[i + 1] * f;
}
// A level is reinforced by the levels above it (its multiples), and loses to a faster
// level (half or two thirds of its period) that is more periodic than itself: a slower
// pulse is the beat only when its own periodicity is at least the faster one's.
double salience(const std::vector<float>& a, double lag, double frame_rate) {
  const double own = at_lag(a, lag);
  const double reinforced = own + 0.5 * at_lag(a, 2.0 * lag) + 0.25 * at_lag(a, 4.0 * lag);
  const double faster = std::max(0.0, at_lag(a, 0.5 * lag) - own) + std::max(0.0, at_lag(a, lag * 2.0 / 3.0) - own);
  return std::max(0.0, reinforced) * std::max(0.0, 1.0 - faster) * log_prior(60.0 * frame_rate / lag);
}

// Where a beat's stroke starts on the waveform: see beats.h, step 5. A place to the
// sample (0.7 ms here) of a beat found to the frame; nullopt when no stroke rises there.
using Refine = std::function<std::optional<double>(double time)>;

Refine fine_refiner(const OnsetSignal& s) {
  return [&s](double t) -> std::optional<double> {
    const std::vector<uint16_t>& e = s.fine;
    const double r = s.fine_rate;
    if (e.size() < 2) return std::nullopt;
    const int64_t size = static_cast<int64_t>(e.size());
    const auto index = [&](double u) {
      return static_cast<int64_t>(std::clamp(std::floor(u * r), 0.0, static_cast<double>(size - 1)));
    };
    const int64_t span = std::max<int64_t>(1, static_cast<int64_t>(0.005 * r));    // the level: the peak over 5 ms
    const int64_t behind = std::max<int64_t>(1, static_cast<int64_t>(0.030 * r));  // the quiet before: over 30 ms
    const int64_t lo = std::max<int64_t>(0, index(t - 0.025) - behind - span), hi = index(t + 0.025) + span;
    // level[i]: the peak of e over [i - span + 1, i].
    std::vector<float> level(static_cast<size_t>(hi - lo + 1));
    for (int64_t i = lo; i <= hi; ++i) {
      float m = 0.0f;
      for (int64_t j = std::max<int64_t>(0, i - span + 1); j <= i; ++j) m = std::max(m, static_cast<float>(e[static_cast<size_t>(j)]));
      level[static_cast<size_t>(i - lo)] = m;
    }
    auto L = [&](int64_t i) { return level[static_cast<size_t>(std::clamp<int64_t>(i, lo, hi) - lo)]; };
    // The strongest rise near t: the level 5 ms on minus the least level over the 30 ms before.
    double best = 0.0;
    int64_t best_at = -1;
    float best_quiet = 0.0f, best_peak = 0.0f;
    for (int64_t i = index(t - 0.025); i <= index(t + 0.025); ++i) {
      float quiet = std::numeric_limits<float>::max();
      for (int64_t j = i - behind; j < i; ++j) quiet = std::min(quiet, L(j));
      const float peak = L(i + span);
      const double rise = peak - quiet;
      if (rise > best && peak > 1.5f * quiet) {
        best = rise;
        best_at = i;
        best_quiet = quiet;
        best_peak = peak;
      }
    }
    if (best_at < 0) return std::nullopt;
    // The first step after the quiet level that rises a quarter of the way to the peak.
    const float threshold = best_quiet + 0.25f * (best_peak - best_quiet);
    for (int64_t i = best_at - span; i <= best_at + span && i < size; ++i) {
      if (i >= 0 && e[static_cast<size_t>(i)] >= threshold && L(i - 1) < threshold) return (static_cast<double>(i) + 0.5) / r;  // the middle of the step it crosses in
    }
    for (int64_t i = best_at; i <= best_at + span && i < size; ++i) {
      if (e[static_cast<size_t>(i)] >= threshold) return (static_cast<double>(i) + 0.5) / r;  // the middle of the step it crosses in
    }
    return std::nullopt;
  };
}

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

// The value at x = 0 of the least-squares quadratic through (x, y).
std::optional<double> quadratic_at_zero(const std::vector<std::pair<double, double>>& xy) {
  if (xy.size() < 4) return std::nullopt;
  double s[5] = {0, 0, 0, 0, 0}, r[3] = {0, 0, 0};
  for (const auto& [x, y] : xy) {
    double p = 1.0;
    for (int k = 0; k < 5; ++k) {
      s[k] += p;
      if (k < 3) r[k] += p * y;
      p *= x;
    }
  }
  // Solve [s0 s1 s2; s1 s2 s3; s2 s3 s4] c = r by Cramer's rule, c0 wanted.
  auto det3 = [](double a, double b, double c, double d, double e, double f, double g, double h, double i) {
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  };
  const double d = det3(s[0], s[1], s[2], s[1], s[2], s[3], s[2], s[3], s[4]);
  if (std::fabs(d) < 1e-12) return std::nullopt;
  const double d0 = det3(r[0], s[1], s[2], r[1], s[2], s[3], r[2], s[3], s[4]);
  return d0 / d;
}

// The onset signal's autocorrelations over windows of kWindowSeconds every
// kWindowHopSeconds (the last window ends at the signal's end), each normalised by its
// value at lag 0.
struct Windows {
  std::vector<size_t> starts;
  size_t win = 0;
  std::vector<std::vector<float>> acf;
};

Windows window_autocorrelations(const std::vector<float>& o, double fr, double lag_max) {
  const size_t n = o.size();
  Windows w;
  w.win = std::min(n, static_cast<size_t>(kWindowSeconds * fr));
  const size_t hop = std::max<size_t>(1, static_cast<size_t>(kWindowHopSeconds * fr));
  const size_t max_lag = std::min(w.win - 1, static_cast<size_t>(4.0 * lag_max) + 2);
  for (size_t s = 0; s + w.win <= n; s += hop) w.starts.push_back(s);
  if (w.starts.empty() || w.starts.back() + w.win < n) w.starts.push_back(n - w.win);
  for (size_t s : w.starts) {
    std::vector<float> a = autocorrelation(o, s, w.win, max_lag);
    if (a[0] > 0.0f) {
      const float a0 = a[0];
      for (float& v : a) v /= a0;
    }
    w.acf.push_back(std::move(a));
  }
  return w;
}

constexpr double kLagStep = 0.25;  // lag resolution of the searches, frames

// Step 2: the beat level of the whole signal, the lag (frames) of the best salience
// summed over the windows.
double global_beat_lag(const Windows& w, double lag_min, double lag_max, double fr) {
  std::vector<double> lags;
  for (double l = lag_min; l <= lag_max + 1e-9; l += kLagStep) lags.push_back(l);
  std::vector<double> total(lags.size(), 0.0);
  for (const auto& a : w.acf) {
    for (size_t i = 0; i < lags.size(); ++i) total[i] += salience(a, lags[i], fr);
  }
  size_t best_i = 0;
  double best_value = 0.0;
  for (size_t i = 0; i < total.size(); ++i) {
    if (total[i] > best_value) {
      best_value = total[i];
      best_i = i;
    }
  }
  return lags.empty() ? lag_min : lags[best_i];
}

// Step 3: the local period of each window (frames), a Viterbi path over the windows
// among the periods within a factor 1.3 of the global one, paying for each change.
std::vector<double> local_periods(const Windows& w, double best_lag, double lag_min, double lag_max) {
  std::vector<double> cand;
  for (double l = best_lag / 1.3; l <= best_lag * 1.3; l += kLagStep) {
    if (l >= lag_min * 0.95 && l <= lag_max * 1.05) cand.push_back(l);
  }
  if (cand.empty()) cand.push_back(best_lag);
  const size_t W = w.acf.size(), C = cand.size();
  std::vector<double> score(C), next(C);
  std::vector<std::vector<uint16_t>> back(W, std::vector<uint16_t>(C, 0));
  auto emission = [&](size_t k) {
    std::vector<double> e(C);
    double m = 1e-12;
    for (size_t c = 0; c < C; ++c) {
      e[c] = std::max(0.0, at_lag(w.acf[k], cand[c]) + 0.5 * at_lag(w.acf[k], 2.0 * cand[c]));
      m = std::max(m, e[c]);
    }
    for (double& v : e) v /= m;
    return e;
  };
  constexpr double kChangeCost = 400.0;  // per squared log of the ratio of the periods
  score = emission(0);
  for (size_t k = 1; k < W; ++k) {
    const std::vector<double> e = emission(k);
    for (size_t c = 0; c < C; ++c) {
      double best = -1e300;
      uint16_t arg = 0;
      // Changes beyond 8 % between windows are not considered.
      const double lo = cand[c] / 1.08, hi = cand[c] * 1.08;
      for (size_t p = 0; p < C; ++p) {
        if (cand[p] < lo || cand[p] > hi) continue;
        const double r = std::log(cand[c] / cand[p]);
        const double v = score[p] - kChangeCost * r * r;
        if (v > best) {
          best = v;
          arg = static_cast<uint16_t>(p);
        }
      }
      next[c] = best + e[c];
      back[k][c] = arg;
    }
    score.swap(next);
  }
  std::vector<size_t> path(W);
  path[W - 1] = static_cast<size_t>(std::max_element(score.begin(), score.end()) - score.begin());
  for (size_t k = W - 1; k > 0; --k) path[k - 1] = back[k][path[k]];
  std::vector<double> local;
  for (size_t k = 0; k < W; ++k) local.push_back(cand[path[k]]);
  return local;
}

// The rival levels, window by window at its own period: half and double the tempo and
// the ternary neighbours, each at its best within 3 % (a level is a peak, not a point),
// against the window's own level.
struct Rivals {
  double half = 0.0, twice = 0.0, worst = 0.0;
};

Rivals rival_levels(const Windows& w, const std::vector<double>& local, double fr) {
  double own = 0.0, h = 0.0, d = 0.0, worst = 0.0;
  for (size_t k = 0; k < w.acf.size(); ++k) {
    auto level = [&](double factor) {
      double m = 0.0;
      for (double f = 0.97; f <= 1.03 + 1e-9; f += 0.005) m = std::max(m, salience(w.acf[k], local[k] * factor * f, fr));
      return m;
    };
    const double o1 = level(1.0), h1 = level(2.0), d1 = level(0.5);
    own += o1;
    h += h1;
    d += d1;
    worst += std::max({h1, d1, level(1.5), level(2.0 / 3.0)});
  }
  own = std::max(own, 1e-12);
  return {h / own, d / own, worst / own};
}

// The period at every frame of an n-frame signal: between the windows' centres, linearly.
std::vector<float> period_per_frame(const Windows& w, const std::vector<double>& local, size_t n) {
  std::vector<float> period(n);
  std::vector<double> centre;
  for (size_t s : w.starts) centre.push_back(static_cast<double>(s) + 0.5 * static_cast<double>(w.win));
  for (size_t i = 0, k = 0; i < n; ++i) {
    const double x = static_cast<double>(i);
    while (k + 1 < centre.size() && centre[k + 1] < x) ++k;
    if (x <= centre.front()) {
      period[i] = static_cast<float>(local.front());
    } else if (k + 1 >= centre.size()) {
      period[i] = static_cast<float>(local.back());
    } else {
      const double f = (x - centre[k]) / (centre[k + 1] - centre[k]);
      period[i] = static_cast<float>(local[k] + f * (local[k + 1] - local[k]));
    }
  }
  return period;
}

// Step 4: dynamic programming (Ellis 2007) with the local period: the beat frames, in
// order, back from the best cumulative score in the last period.
std::vector<size_t> dynamic_beat_frames(const std::vector<float>& o, const std::vector<float>& period) {
  const size_t n = o.size();
  std::vector<float> cumulative(n, 0.0f);
  std::vector<int32_t> previous(n, -1);
  constexpr double kTightness = 100.0;
  double mean_o = 0.0;
  for (float v : o) mean_o += v;
  mean_o /= static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double p = period[i];
    const int64_t from = static_cast<int64_t>(i) - static_cast<int64_t>(std::round(2.0 * p));
    const int64_t to = static_cast<int64_t>(i) - static_cast<int64_t>(std::round(0.5 * p));
    double best = 0.0;
    int64_t arg = -1;
    for (int64_t j = std::max<int64_t>(0, from); j <= to; ++j) {
      const double r = std::log(static_cast<double>(static_cast<int64_t>(i) - j) / p);
      const double v = cumulative[static_cast<size_t>(j)] - kTightness * r * r;
      if (arg < 0 || v > best) {
        best = v;
        arg = j;
      }
    }
    // Onsets over the mean add, the quiet between them costs a little.
    cumulative[i] = static_cast<float>((o[i] - 0.5 * mean_o) + (arg >= 0 ? std::max(0.0, best) : 0.0));
    previous[i] = arg >= 0 && best > 0.0 ? static_cast<int32_t>(arg) : -1;
  }
  // The last beat: the best cumulative score in the last period that is a local maximum.
  int64_t last = -1;
  {
    const size_t p = static_cast<size_t>(std::round(period.back()));
    double best = -1e300;
    for (size_t i = n > p ? n - p : 0; i < n; ++i) {
      if (cumulative[i] > best) {
        best = cumulative[i];
        last = static_cast<int64_t>(i);
      }
    }
  }
  std::vector<size_t> frames;
  for (int64_t i = last; i >= 0; i = previous[static_cast<size_t>(i)]) frames.push_back(static_cast<size_t>(i));
  std::reverse(frames.begin(), frames.end());
  return frames;
}

// Step 5's smoothing: each beat moved to the local quadratic over +-4 beats (a line near
// the ends, where the window is one-sided), fitted without the points more than 30 ms
// off a first fit; a beat keeps its own time when the fit is not possible. Increasing.
std::vector<double> smooth_beat_times(const std::vector<double>& raw) {
  std::vector<double> smooth(raw.size());
  for (size_t i = 0; i < raw.size(); ++i) {
    std::vector<std::pair<double, double>> xy;
    const size_t a = i >= 4 ? i - 4 : 0, b = std::min(raw.size(), i + 5);
    for (size_t j = a; j < b; ++j) xy.emplace_back(static_cast<double>(j) - static_cast<double>(i), raw[j] - raw[i]);
    const bool inner = i >= 4 && i + 4 < raw.size();
    auto local_fit = [&](const std::vector<std::pair<double, double>>& pts) -> std::optional<double> {
      if (inner) return quadratic_at_zero(pts);
      double la = 0.0, lb = 0.0;
      if (pts.size() >= 3 && fit_line(pts, la, lb)) return la;
      return std::nullopt;
    };
    std::optional<double> fit = local_fit(xy);
    if (fit) {
      // Refit without the outliers of the first fit (judged by their distance to a line
      // through the neighbours).
      std::vector<std::pair<double, double>> kept;
      double la = 0.0, lb = 0.0;
      if (fit_line(xy, la, lb)) {
        for (const auto& [x, y] : xy) {
          if (std::fabs(la + lb * x - y) <= 0.030) kept.emplace_back(x, y);
        }
        if (auto refit = local_fit(kept)) fit = refit;
      }
    }
    smooth[i] = raw[i] + (fit && std::fabs(*fit) <= 0.030 ? *fit : 0.0);
  }
  for (size_t i = 1; i < smooth.size(); ++i) {
    if (!(smooth[i] > smooth[i - 1])) smooth[i] = raw[i] > smooth[i - 1] ? raw[i] : smooth[i - 1] + 1e-3;
  }
  return smooth;
}

// A beat the dynamic programming found: its frame's time, the stroke's time when one
// was found near it, and whether the signal near it passes the hit level.
struct FoundBeat {
  double frame_time;
  std::optional<double> refined;
  bool hit;
};

// The share of beats on an onset whose distance to the neighbours is within 10 % of the
// local period.
double beat_regularity(const OnsetSignal& signal, const std::vector<FoundBeat>& beats, const std::vector<double>& raw,
                       const std::vector<float>& period) {
  const double fr = signal.frame_rate;
  const size_t n = period.size();
  size_t regular = 0;
  for (size_t i = 0; i < beats.size(); ++i) {
    const size_t f = static_cast<size_t>(std::clamp(std::round((beats[i].frame_time - signal.frame_delay) * fr), 0.0,
                                                    static_cast<double>(n - 1)));
    const double p = period[f] / fr;
    bool ok = beats[i].hit;
    if (i > 0) ok = ok && std::fabs(raw[i] - raw[i - 1] - p) <= 0.1 * p;
    if (i + 1 < beats.size()) ok = ok && std::fabs(raw[i + 1] - raw[i] - p) <= 0.1 * p;
    if (ok) ++regular;
  }
  return static_cast<double>(regular) / static_cast<double>(beats.size());
}

BeatTracking track_signal(const OnsetSignal& signal, const Refine& refine, const BeatOptions& options) {
  BeatTracking out;
  if (!(options.min_bpm > 0.0) || !(options.max_bpm > options.min_bpm)) {
    out.error = "the tempo range must satisfy 0 < min_bpm < max_bpm";
    return out;
  }
  const double fr = signal.frame_rate;
  const std::vector<float> o = onset_strength(signal);
  const std::vector<size_t> peaks = onset_peaks(o, fr);
  if (peaks.size() < kMinOnsets) {
    out.error = "found " + std::to_string(peaks.size()) + " onsets, too few for a tempo (at least " +
                std::to_string(kMinOnsets) + " are needed)";
    return out;
  }
  const size_t n = o.size();
  const double lag_min = 60.0 * fr / options.max_bpm, lag_max = 60.0 * fr / options.min_bpm;
  const Windows windows = window_autocorrelations(o, fr, lag_max);
  const double best_lag = global_beat_lag(windows, lag_min, lag_max, fr);
  const std::vector<double> local = local_periods(windows, best_lag, lag_min, lag_max);
  const Rivals rivals = rival_levels(windows, local, fr);
  const std::vector<float> period = period_per_frame(windows, local, n);
  const std::vector<size_t> frames = dynamic_beat_frames(o, period);

  // Step 5: on the onsets, then trimmed and smoothed.
  const double hit_level = 0.5;  // a beat is on an onset when the signal near it passes this
  auto hit_at = [&](size_t f) {
    double m = 0.0;
    for (size_t j = f > 2 ? f - 2 : 0; j < std::min(n, f + 3); ++j) m = std::max(m, static_cast<double>(o[j]));
    return m >= hit_level;
  };
  // Beats from the first onset to the last one.
  const double first_onset = signal.frame_time(static_cast<double>(peaks.front()));
  const double last_onset = signal.frame_time(static_cast<double>(peaks.back()));
  std::vector<FoundBeat> beats;
  for (size_t f : frames) {
    const double t = signal.frame_time(static_cast<double>(f));
    if (t < first_onset - 0.06 || t > last_onset + 0.06) continue;
    beats.push_back({t, std::nullopt, hit_at(f)});
  }
  while (!beats.empty() && !beats.front().hit) beats.erase(beats.begin());
  while (!beats.empty() && !beats.back().hit) beats.pop_back();
  if (beats.size() < 2) {
    out.error = "no regular beat: the onsets do not follow a pulse";
    return out;
  }
  std::vector<double> shifts;
  for (FoundBeat& b : beats) {
    b.refined = refine(b.frame_time);
    if (b.refined) shifts.push_back(*b.refined - b.frame_time);
  }
  const double shift = shifts.empty() ? 0.0 : percentile(shifts, 0.5);
  std::vector<double> raw;
  for (const FoundBeat& b : beats) raw.push_back(b.refined ? *b.refined : b.frame_time + shift);
  const std::vector<double> smooth = smooth_beat_times(raw);

  BeatResult r;
  r.onset_count = peaks.size();
  for (double t : smooth) {
    if (t >= 0.0 && t <= signal.duration) r.beats.push_back(t);
  }
  if (r.beats.size() < 2) {
    out.error = "no beat inside the audio";
    return out;
  }
  std::vector<std::pair<double, double>> line;
  for (size_t i = 0; i < r.beats.size(); ++i) line.emplace_back(static_cast<double>(i), r.beats[i]);
  double a = 0.0, b = best_lag / fr;
  if (!fit_line(line, a, b)) b = best_lag / fr;
  r.bpm = 60.0 / b;
  r.offset = r.beats.front();
  const double regularity = beat_regularity(signal, beats, raw, period);
  const double level_margin = std::clamp((1.0 - rivals.worst) / 0.3, 0.0, 1.0);
  r.confidence = std::clamp(level_margin * regularity, 0.0, 1.0);
  r.half_tempo_strength = rivals.half;
  r.double_tempo_strength = rivals.twice;
  out.result = std::move(r);
  return out;
}

}  // namespace

std::vector<Onset> detect_onsets(const DecodedAudio& audio) {
  std::vector<Onset> onsets;
  if (audio.sample_rate <= 0 || audio.samples.empty()) return onsets;
  OnsetBuilder builder(audio.sample_rate);
  if (!builder.ok()) return onsets;
  builder.feed(audio.samples);
  const OnsetSignal s = builder.finish();
  const std::vector<float> o = onset_strength(s);
  const Refine refine = fine_refiner(s);
  for (size_t p : onset_peaks(o, s.frame_rate)) {
    const double t = s.frame_time(static_cast<double>(p));
    onsets.push_back({refine(t).value_or(t), static_cast<float>(o[p])});
  }
  return onsets;
}

BeatTracking track_beats(const DecodedAudio& audio, const BeatOptions& options) {
  BeatTracking out;
  if (audio.sample_rate <= 0 || audio.samples.empty()) {
    out.error = "found 0 onsets, too few for a tempo (at least " + std::to_string(kMinOnsets) + " are needed)";
    return out;
  }
  OnsetBuilder builder(audio.sample_rate);
  if (!builder.ok()) {
    out.error = "aubio could not set up its phase vocoder";
    return out;
  }
  builder.feed(audio.samples);
  const OnsetSignal s = builder.finish();
  return track_signal(s, fine_refiner(s), options);
}

BeatTracking track_beats_file(const std::string& path, const BeatOptions& options, AudioInfo* info, double* duration) {
  BeatTracking out;
  std::unique_ptr<OnsetBuilder> builder;
  const std::optional<Error> e = stream_audio_file(
      path,
      [&](const AudioInfo& i) {
        if (info) *info = i;
        builder = std::make_unique<OnsetBuilder>(i.sample_rate);
      },
      [&](std::span<const float> block) { builder->feed(block); });
  if (e) {
    out.error = e;
    return out;
  }
  if (!builder || !builder->ok()) {
    out.error = path + ": aubio could not set up its phase vocoder";
    return out;
  }
  const OnsetSignal s = builder->finish();
  if (duration) *duration = s.duration;
  out = track_signal(s, fine_refiner(s), options);
  return out;
}

BeatTracking track_beats_from_onsets(const std::vector<Onset>& onsets, double duration, const BeatOptions& options) {
  BeatTracking out;
  if (onsets.size() < kMinOnsets) {
    out.error = "found " + std::to_string(onsets.size()) + " onsets, too few for a tempo (at least " +
                std::to_string(kMinOnsets) + " are needed)";
    return out;
  }
  OnsetSignal s;
  s.frame_rate = 11025.0 / kHop;
  s.frame_delay = 0.0;
  s.duration = duration;
  const double end = std::max(duration, onsets.back().time + 0.1);
  s.flux.assign(static_cast<size_t>(end * s.frame_rate) + 2, 0.0f);
  for (const Onset& o : onsets) {
    const double f = o.time * s.frame_rate;
    if (!(f >= 0.0) || f >= static_cast<double>(s.flux.size() - 1)) continue;
    const size_t i = static_cast<size_t>(std::round(f));
    s.flux[i] = std::max(s.flux[i], o.strength);
  }
  std::vector<double> times;
  for (const Onset& o : onsets) times.push_back(o.time);
  std::sort(times.begin(), times.end());
  const Refine refine = [&times](double t) -> std::optional<double> {
    const auto it = std::lower_bound(times.begin(), times.end(), t);
    double best = 1e300;
    std::optional<double> nearest;
    for (auto j : {it, it == times.begin() ? it : it - 1}) {
      if (j == times.end()) continue;
      if (std::fabs(*j - t) < best && std::fabs(*j - t) <= 0.025) {
        best = std::fabs(*j - t);
        nearest = *j;
      }
    }
    return nearest;
  };
  return track_signal(s, refine, options);
}

namespace {

BeatTracking aubio_result(const std::vector<double>& beats, double bpm, double confidence) {
  BeatTracking out;
  if (beats.size() < 2) {
    out.error = "aubio found " + std::to_string(beats.size()) + " beats";
    return out;
  }
  BeatResult r;
  r.beats = beats;
  r.bpm = bpm;
  r.confidence = confidence;
  r.offset = beats.front();
  out.result = std::move(r);
  return out;
}

}  // namespace

BeatTracking track_beats_aubio(const DecodedAudio& audio) {
  const uint_t win = 1024, hop = 512;
  std::unique_ptr<aubio_tempo_t, TempoDeleter> tempo(
      new_aubio_tempo("default", win, hop, static_cast<uint_t>(audio.sample_rate)));
  std::unique_ptr<fvec_t, FvecDeleter> in(new_fvec(hop)), out(new_fvec(1));
  if (!tempo || !in || !out) return aubio_result({}, 0.0, 0.0);
  std::vector<double> beats;
  const std::vector<float>& s = audio.samples;
  for (size_t pos = 0; pos < s.size(); pos += hop) {
    for (uint_t i = 0; i < hop; ++i) in->data[i] = pos + i < s.size() ? s[pos + i] : 0.0f;
    aubio_tempo_do(tempo.get(), in.get(), out.get());
    if (out->data[0] != 0.0f) beats.push_back(aubio_tempo_get_last_s(tempo.get()));
  }
  return aubio_result(beats, aubio_tempo_get_bpm(tempo.get()), aubio_tempo_get_confidence(tempo.get()));
}

BeatTracking track_beats_aubio_file(const std::string& path) {
  const uint_t win = 1024, hop = 512;
  // meihua's own checks first: one located line for a file aubio would refuse (aubio
  // prints its own errors).
  if (auto e = probe_audio_file(path)) {
    BeatTracking out;
    out.error = std::move(e);
    return out;
  }
  std::unique_ptr<aubio_source_t, SourceDeleter> source(new_aubio_source(path.c_str(), 0, hop));
  if (!source) {
    BeatTracking out;
    out.error = path + ": aubio cannot read it";
    return out;
  }
  std::unique_ptr<aubio_tempo_t, TempoDeleter> tempo(
      new_aubio_tempo("default", win, hop, aubio_source_get_samplerate(source.get())));
  std::unique_ptr<fvec_t, FvecDeleter> in(new_fvec(hop)), out(new_fvec(1));
  if (!tempo || !in || !out) return aubio_result({}, 0.0, 0.0);
  std::vector<double> beats;
  uint_t read = 0;
  do {
    aubio_source_do(source.get(), in.get(), &read);
    aubio_tempo_do(tempo.get(), in.get(), out.get());
    if (out->data[0] != 0.0f) beats.push_back(aubio_tempo_get_last_s(tempo.get()));
  } while (read == hop);
  return aubio_result(beats, aubio_tempo_get_bpm(tempo.get()), aubio_tempo_get_confidence(tempo.get()));
}

}  // namespace meihua::audio
