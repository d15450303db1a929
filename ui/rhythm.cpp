#include "ui/rhythm.h"

#include "core/rhythm/rhythm.h"
#include "core/anim/rig.h"
#include "ui/editor_model.h"
#include "ui/model_caches.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>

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

namespace {

const Skeleton& skeleton() {
  static const Skeleton s;
  return s;
}

// A rhythm edit: `change` sets controls of the whole document on `doc` (a copy of the
// model's) and regenerates it, returning "" or why it cannot; one history entry over the
// whole document (keys, jumps, routine, tempo, exaggeration).
Result rhythm_edit(EditorModel& model, std::string_view label, uint64_t merge,
                   const std::function<std::string(Performance& doc)>& change) {
  std::string error;
  const bool done = model.history.perform(
      model.doc, label, kWholeDocument,
      [&](Performance& doc) {
        Performance next = doc;
        error = change(next);
        if (!error.empty()) return false;
        doc = std::move(next);
        return true;
      },
      merge);
  if (!done) return command_failed(model, error.empty() ? std::string(label) + ": nothing changed" : error);
  model.refresh();
  return {};
}

std::string error_text(std::string_view what, const Error& e) {
  return std::string(what) + ": " + e.message;
}

// `doc` takes the rhythm that a core operation gave `changed` (the routine's lengths,
// timing and jumps, the tempo map, the exaggeration) and is regenerated with doc's hand
// edits kept, their time offsets scaled with their items (the core operation itself
// regenerates without them).
std::string keep_hand_edits(Performance& doc, const Performance& changed, std::string_view what) {
  Performance next = doc;
  next.routine = changed.routine;
  next.tempo = changed.tempo;
  next.exaggerate = changed.exaggerate;
  if (const auto e = regenerate_rhythm(doc, next, skeleton())) return error_text(what, *e);
  doc = std::move(next);
  return "";
}

// The clamps of a regenerated document in one status line ("" when none).
std::string clamp_text(const Performance& doc) {
  std::string out;
  size_t n = 0;
  for (size_t i = 0; i < doc.reports.size(); ++i) {
    if (doc.reports[i].clamp.empty()) continue;
    if (++n <= 2) out += (out.empty() ? "" : "; ") + ("routine[" + std::to_string(i) + "] " + doc.reports[i].clamp);
  }
  if (n > 2) out += fmt::format(" and {} more items", n - 2);
  return out.empty() ? out : "clamped to the rig's reach: " + out;
}

}  // namespace

Result set_tempo(EditorModel& model, const std::optional<TempoSettings>& tempo, uint64_t merge) {
  if (tempo) {
    if (const auto problem = check_tempo(*tempo)) {
      return command_failed(model, "tempo: " + problem->to_string());
    }
  }
  const std::optional<TempoMap> next = tempo ? std::optional<TempoMap>(TempoMap(*tempo)) : std::nullopt;
  if (next == model.doc.tempo) return {};
  std::string left;  // why the keys were left as they were
  const Result r = rhythm_edit(
      model, tempo ? (model.doc.tempo ? "change tempo" : "add tempo map") : "remove tempo map", merge,
      [&](Performance& doc) -> std::string {
        if (!doc.routine.empty()) {
          Performance retimed = doc;
          if (const auto e = meihua::set_tempo(retimed, skeleton(), next); !e) {
            doc = std::move(retimed);
            return "";
          } else {
            left = e->message;
          }
        }
        doc.tempo = next;  // nothing to retime, or a routine that does not generate
        return "";
      });
  if (r && !left.empty()) model.status = "tempo set; the keys were not retimed: " + left;
  return r;
}

Result set_exaggeration(EditorModel& model, float x, uint64_t merge) {
  if (!std::isfinite(x) || x < 0.0f || x > kMaxExaggeration) {
    return command_failed(model, fmt::format("exaggeration: {} is outside 0 to {}", x, kMaxExaggeration));
  }
  if (x == model.doc.exaggerate) return {};
  const Result r = rhythm_edit(model, "exaggeration", merge, [&](Performance& doc) -> std::string {
    Performance next = doc;
    next.exaggerate = x;
    if (const auto e = regenerate_rhythm(doc, next, skeleton())) return error_text("exaggeration", *e);
    doc = std::move(next);
    return "";
  });
  if (r) model.status = clamp_text(model.doc);
  return r;
}

Result set_timing_of_all(EditorModel& model, const ItemTiming& t, uint64_t merge) {
  for (double w : {t.anticipation, t.action, t.reaction, t.hold}) {
    if (!std::isfinite(w) || w < 0.0 || w > 1e6) return command_failed(model, "timing: a phase weight must be a number from 0 up");
  }
  if (!std::isfinite(t.accent) || t.accent > 1e6) return command_failed(model, "timing: the accent must be a beat of the item, or none");
  if (!std::isfinite(t.swing) || std::fabs(t.swing) > kMaxSwing) {
    return command_failed(model, fmt::format("timing: swing must be within -{0} to {0} of a beat", kMaxSwing));
  }
  if (model.doc.routine.empty()) return command_failed(model, "timing: the routine has no items");
  if (std::all_of(model.doc.routine.begin(), model.doc.routine.end(), [&](const RoutineItem& i) { return i.timing == t; })) return {};
  return rhythm_edit(model, "timing of every item", merge, [&](Performance& doc) -> std::string {
    Performance next = doc;
    for (RoutineItem& item : next.routine) item.timing = t;
    if (const auto e = regenerate_rhythm(doc, next, skeleton())) return error_text("timing", *e);
    doc = std::move(next);
    return "";
  });
}

Result fit_to_drum(EditorModel& model, const std::vector<double>& beats) {
  if (beats.size() < 2) return command_failed(model, "fit to the drum: the drum has fewer than two beats");
  if (model.doc.routine.empty()) return command_failed(model, "fit to the drum: the routine has no items");
  for (size_t k = 1; k < beats.size(); ++k) {
    if (!std::isfinite(beats[k - 1]) || !(beats[k] > beats[k - 1])) return command_failed(model, "fit to the drum: the beats are not in order");
  }
  FitReport report;
  const Result r = rhythm_edit(model, "fit to the drum", 0, [&](Performance& doc) -> std::string {
    Performance fitted = doc;
    report = fit_to_beats(fitted, skeleton(), beats);
    if (report.error) return "fit to the drum: " + report.error->message;
    return keep_hand_edits(doc, fitted, "fit to the drum");
  });
  if (r) {
    model.status = fmt::format("fitted {} item{} to the drum: every contact in the recording within {:.1f} ms of a beat", report.items,
                               report.items == 1 ? "" : "s", report.worst * 1e3);
    if (report.overrun_beats > 0.0) {
      model.status += fmt::format(" (even at its shortest the routine outlasts the recording by {:g} beats, {:.1f} s: its last {} contacts are on the drum's tempo, continued)",
                                  report.overrun_beats, report.outlasts, report.contacts_after);
    }
  }
  return r;
}

Result land_on_beat(EditorModel& model, size_t index, float max_v0) {
  if (index >= model.doc.routine.size()) return command_failed(model, "land on the beat: no routine item " + std::to_string(index));
  if (!(max_v0 > 0.0f) || max_v0 > 100.0f) return command_failed(model, "land on the beat: the largest V0 must be in (0, 100] m/s");
  BeatLanding l;
  const Result r = rhythm_edit(model, "land on the beat", 0, [&](Performance& doc) -> std::string {
    Performance landed = doc;
    l = apply_land_on_beat(landed, skeleton(), index, max_v0);
    if (!l.ok) return "land on the beat: " + l.why;
    return keep_hand_edits(doc, landed, "land on the beat");
  });
  if (r) {
    model.status = fmt::format("routine[{}] lands on the beat at {:.3f} s: V0 {:.2f} m/s, {} arc, flight {:.3f} s", index, l.beat_time,
                               l.v0, l.high_arc ? "high" : "low", l.flight);
  }
  return r;
}

const std::vector<ItemRhythm>& item_rhythm(const EditorModel& model) {
  ItemRhythmCache& c = model.caches.get().item_rhythm;
  std::vector<ItemRhythm>& out = c.items;
  if (c.model == &model && c.epoch == model.epoch && c.revision == model.history.revision() && c.size == model.history.size()) {
    return out;
  }
  c.model = &model;
  c.epoch = model.epoch;
  c.revision = model.history.revision();
  c.size = model.history.size();
  out.clear();
  Performance doc = model.doc;
  if (doc.routine.empty() || generate_timeline(doc, skeleton())) return out;
  const TempoMap tempo = performance_tempo(doc);
  for (const ItemReport& r : doc.reports) {
    out.push_back({r.start, r.end, tempo.beat_at(r.end) - tempo.beat_at(r.start), r.exaggerate, r.clamp});
  }
  return out;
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
