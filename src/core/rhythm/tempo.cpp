#include "core/rhythm/tempo.h"

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <numeric>
#include <cmath>
#include <stdexcept>

namespace meihua {
namespace {

std::string num(double v) {
  if (!std::isfinite(v)) return v != v ? "NaN" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::optional<Error> bpm_problem(double bpm, std::string pointer) {
  if (!std::isfinite(bpm)) return Error{std::move(pointer), "BPM is not a finite number"};
  if (bpm < kMinBpm || bpm > kMaxBpm) {
    return Error{std::move(pointer), "BPM must lie in [" + num(kMinBpm) + ", " + num(kMaxBpm) + "], got " + num(bpm)};
  }
  return std::nullopt;
}

// Beat positions within this distance of a whole (or sub-) beat count as on it.
constexpr double kOnBeat = 1e-6;

void check_division(int division) {
  if (division < 1 || division > 4) {
    throw std::invalid_argument("beat division must be 1, 2, 3 or 4, got " + std::to_string(division));
  }
}

}  // namespace

std::optional<Error> check_tempo(const TempoSettings& s) {
  if (auto p = bpm_problem(s.bpm, "/tempo/bpm")) return p;
  if (!std::isfinite(s.first_beat)) return Error{"/tempo/first_beat", "first beat time is not a finite number"};
  if (std::fabs(s.first_beat) > kMaxFirstBeatSeconds) {
    return Error{"/tempo/first_beat", "first beat time must lie within +-" + num(kMaxFirstBeatSeconds) +
                                          " s, got " + num(s.first_beat)};
  }
  if (s.beats_per_bar < 1 || s.beats_per_bar > kMaxBeatsPerBar) {
    return Error{"/tempo/beats_per_bar", "beats per bar must lie in [1, " + std::to_string(kMaxBeatsPerBar) +
                                             "], got " + std::to_string(s.beats_per_bar)};
  }
  if (s.changes.size() > kMaxTempoChanges) {
    return Error{"/tempo/changes", "at most " + std::to_string(kMaxTempoChanges) + " tempo changes, got " +
                                       std::to_string(s.changes.size())};
  }
  double previous = 0.0;
  for (size_t i = 0; i < s.changes.size(); ++i) {
    const TempoChange& c = s.changes[i];
    const std::string at = "/tempo/changes/" + std::to_string(i) + "/";
    if (!std::isfinite(c.beat)) return Error{at + "beat", "tempo change beat is not a finite number"};
    if (c.beat <= 0.0 || c.beat > kMaxTempoChangeBeat) {
      return Error{at + "beat", "a tempo change must be at a beat in (0, " + num(kMaxTempoChangeBeat) +
                                           "], got " + num(c.beat)};
    }
    if (i > 0 && c.beat <= previous) {
      return Error{at + "beat", "tempo changes must be at increasing beats (" + num(c.beat) + " after " +
                                           num(previous) + ")"};
    }
    if (auto p = bpm_problem(c.bpm, at + "bpm")) return p;
    previous = c.beat;
  }
  return std::nullopt;
}

TempoMap::TempoMap() : TempoMap(TempoSettings{}) {}

TempoMap::TempoMap(TempoSettings settings) : settings_(std::move(settings)) {
  if (auto p = check_tempo(settings_)) throw std::invalid_argument(p->to_string());
  segments_.reserve(settings_.changes.size() + 1);
  segments_.push_back({0.0, settings_.first_beat, settings_.bpm});
  for (const TempoChange& c : settings_.changes) {
    const Segment& last = segments_.back();
    segments_.push_back({c.beat, last.time + (c.beat - last.beat) * 60.0 / last.bpm, c.bpm});
  }
}

size_t TempoMap::segment_for_beat(double beat) const {
  // The last segment starting at or before `beat` (segment 0 also covers negative beats).
  const auto it = std::upper_bound(segments_.begin() + 1, segments_.end(), beat,
                                   [](double b, const Segment& s) { return b < s.beat; });
  return static_cast<size_t>(it - segments_.begin()) - 1;
}

size_t TempoMap::segment_for_time(double time) const {
  const auto it = std::upper_bound(segments_.begin() + 1, segments_.end(), time,
                                   [](double t, const Segment& s) { return t < s.time; });
  return static_cast<size_t>(it - segments_.begin()) - 1;
}

double TempoMap::time_at(double beat) const {
  const Segment& s = segments_[segment_for_beat(beat)];
  return s.time + (beat - s.beat) * 60.0 / s.bpm;
}

double TempoMap::beat_at(double time) const {
  const Segment& s = segments_[segment_for_time(time)];
  return s.beat + (time - s.time) * s.bpm / 60.0;
}

double TempoMap::bpm_at_beat(double beat) const { return segments_[segment_for_beat(beat)].bpm; }
double TempoMap::bpm_at_time(double time) const { return segments_[segment_for_time(time)].bpm; }

BarBeat TempoMap::bar_beat(double beat) const {
  double whole = std::floor(beat);
  double fraction = beat - whole;
  if (1.0 - fraction < kOnBeat) {  // 7.9999999 reads as beat 8
    whole += 1.0;
    fraction = 0.0;
  } else if (fraction < kOnBeat) {
    fraction = 0.0;
  }
  const double bpb = settings_.beats_per_bar;
  const double bar = std::floor(whole / bpb);
  BarBeat out;
  out.bar = static_cast<int64_t>(bar) + 1;
  out.beat = static_cast<int>(whole - bar * bpb) + 1;
  out.fraction = fraction;
  return out;
}

std::string TempoMap::label(double beat) const {
  const BarBeat bb = bar_beat(beat);
  std::string out = std::to_string(bb.bar) + "." + std::to_string(bb.beat);
  if (bb.fraction == 0.0) return out;
  for (int d = 2; d <= 4; ++d) {
    for (int n = 1; n < d; ++n) {
      if (std::gcd(n, d) != 1) continue;
      if (std::fabs(bb.fraction - static_cast<double>(n) / d) < kOnBeat) {
        return out + "+" + std::to_string(n) + "/" + std::to_string(d);
      }
    }
  }
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.2f", bb.fraction);
  return out + "+" + (bb.fraction >= 0.995 ? std::string("0.99") : std::string(buf));
}

double TempoMap::bar_start_beat(int64_t bar) const {
  return static_cast<double>(bar - 1) * settings_.beats_per_bar;
}

double TempoMap::snap_beat(double time, int division) const {
  check_division(division);
  const double d = division;
  const double b = beat_at(time);
  const double lo = std::floor(b * d) / d;
  const double hi = lo + 1.0 / d;
  return std::fabs(time_at(hi) - time) < std::fabs(time - time_at(lo)) ? hi : lo;
}

double TempoMap::snap(double time, int division) const { return time_at(snap_beat(time, division)); }

std::vector<GridLine> TempoMap::grid(double t0, double t1, int division, size_t max_lines) const {
  check_division(division);
  std::vector<GridLine> out;
  if (!(t1 >= t0) || !std::isfinite(t0) || !std::isfinite(t1)) return out;
  const double d = division;
  double k = std::ceil(beat_at(t0) * d - kOnBeat);
  while (out.size() < max_lines) {
    const double beat = k / d;
    const double t = time_at(beat);
    if (t > t1) break;
    if (t >= t0 - 1e-12) {
      GridLine g;
      g.time = t;
      g.beat = beat;
      const double ki = std::fmod(k, d);
      g.whole = ki == 0.0;
      g.bar = g.whole && bar_beat(beat).beat == 1;
      out.push_back(g);
    }
    k += 1.0;
  }
  return out;
}

}  // namespace meihua
