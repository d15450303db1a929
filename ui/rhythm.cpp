#include "ui/rhythm.h"

#include "ui/editor_model.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace meihua::ui {

const char* beat_snap_name(BeatSnap snap) {
  switch (snap) {
    case BeatSnap::off: return "off";
    case BeatSnap::beat: return "beat";
    case BeatSnap::half: return "1/2";
    case BeatSnap::third: return "1/3";
    case BeatSnap::quarter: return "1/4";
  }
  return "off";
}

int beat_snap_division(BeatSnap snap) {
  switch (snap) {
    case BeatSnap::off: return 0;
    case BeatSnap::beat: return 1;
    case BeatSnap::half: return 2;
    case BeatSnap::third: return 3;
    case BeatSnap::quarter: return 4;
  }
  return 0;
}

double snap_to_beat(const Performance& doc, double t, BeatSnap snap) {
  const int division = beat_snap_division(snap);
  if (division == 0 || !doc.tempo || !std::isfinite(t)) return t;
  return doc.tempo->snap(t, division);
}

// ---- tap tempo ----------------------------------------------------------------------

void TapTempo::tap(double clock, std::optional<double> playhead) {
  if (!std::isfinite(clock)) return;
  if (playhead && !std::isfinite(*playhead)) playhead.reset();
  if (!taps_.empty()) {
    const double gap = clock - taps_.back().clock;
    double interval = kResetSeconds;
    if (taps_.size() >= 2) interval = std::min(interval, 3.0 * (taps_.back().clock - taps_[taps_.size() - 2].clock));
    if (!(gap > 0.0) || gap > interval) taps_.clear();
  }
  taps_.push_back({clock, playhead});
  if (taps_.size() > kMaxTaps) taps_.erase(taps_.begin());
}

namespace {

// Least-squares line through (i, y_i): y = a + b i.
struct Line {
  double a = 0.0, b = 0.0;
};
template <class Get>
Line fit_line(size_t n, Get y) {
  double si = 0, sy = 0, sii = 0, siy = 0;
  for (size_t i = 0; i < n; ++i) {
    const double x = static_cast<double>(i), v = y(i);
    si += x, sy += v, sii += x * x, siy += x * v;
  }
  const double dn = static_cast<double>(n);
  const double den = dn * sii - si * si;
  Line l;
  l.b = den > 0.0 ? (dn * siy - si * sy) / den : 0.0;
  l.a = (sy - l.b * si) / dn;
  return l;
}

}  // namespace

std::optional<double> TapTempo::bpm() const {
  if (taps_.size() < 2) return std::nullopt;
  const Line l = fit_line(taps_.size(), [&](size_t i) { return taps_[i].clock; });
  if (!(l.b > 0.0)) return std::nullopt;
  const double bpm = 60.0 / l.b;
  if (!(bpm >= kMinBpm && bpm <= kMaxBpm)) return std::nullopt;
  return bpm;
}

std::optional<TempoSettings> TapTempo::apply(const TempoSettings& base) const {
  const std::optional<double> tempo = bpm();
  if (!tempo) return std::nullopt;
  TempoSettings out = base;
  out.bpm = *tempo;
  const bool placed = std::all_of(taps_.begin(), taps_.end(), [](const Tap& t) { return t.playhead.has_value(); });
  if (placed) {
    // Where the taps fall on the performance's clock: the first tap starts a bar.
    const Line l = fit_line(taps_.size(), [&](size_t i) { return *taps_[i].playhead; });
    const double beat = 60.0 / *tempo;
    const double bar = beat * std::max(1, base.beats_per_bar);
    double first = l.a;
    if (std::isfinite(first)) {
      first -= std::floor((first + bar) / bar) * bar;  // the earliest bar line at or after -1 bar
      if (first < -bar) first += bar;
      out.first_beat = std::clamp(first, -kMaxFirstBeatSeconds, kMaxFirstBeatSeconds);
    }
  }
  if (check_tempo(out)) out.changes.clear();  // changes that no longer fit the new start
  if (check_tempo(out)) return std::nullopt;
  return out;
}

// ---- edits --------------------------------------------------------------------------

Result set_tempo(EditorModel& model, const std::optional<TempoSettings>& tempo, uint64_t merge) {
  if (tempo) {
    if (const auto problem = check_tempo(*tempo)) {
      return command_failed(model, "tempo: " + (problem->field.empty() ? "" : problem->field + ": ") + problem->message);
    }
  }
  const std::optional<TempoMap> next = tempo ? std::optional<TempoMap>(TempoMap(*tempo)) : std::nullopt;
  if (next == model.doc.tempo) return {};
  const bool done = model.history.perform(
      model.doc, tempo ? (model.doc.tempo ? "change tempo" : "add tempo map") : "remove tempo map", kSettingsPart,
      [&](Performance& doc) {
        doc.tempo = next;
        return true;
      },
      merge);
  model.refresh();
  return {done, ""};
}

Result set_audio_path(EditorModel& model, const std::string& audio) {
  std::string written = audio;
  if (!audio.empty() && !model.path.empty()) {
    // Relative to the performance file's folder when the audio lies inside it.
    std::error_code ec;
    const std::filesystem::path folder = std::filesystem::absolute(std::filesystem::path(model.path), ec).parent_path();
    const std::filesystem::path file = std::filesystem::absolute(std::filesystem::path(audio), ec);
    if (!ec) {
      const std::filesystem::path rel = file.lexically_relative(folder);
      if (!rel.empty() && *rel.begin() != "..") written = rel.generic_string();
    }
  }
  if (written.size() > 4096) return command_failed(model, "audio: the path is longer than 4096 bytes");
  for (char c : written) {
    if (static_cast<unsigned char>(c) < 0x20) return command_failed(model, "audio: the path holds a control character");
  }
  if (written == model.doc.audio) return {};
  const bool done = model.history.perform(model.doc, written.empty() ? "remove audio" : "set audio", kSettingsPart,
                                          [&](Performance& doc) {
                                            doc.audio = written;
                                            return true;
                                          });
  model.refresh();
  return {done, ""};
}

}  // namespace meihua::ui
