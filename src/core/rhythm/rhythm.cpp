#include "core/rhythm/rhythm.h"

#include "core/choreography/jump.h"
#include "core/choreography/routine_edits.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace meihua {
namespace {

// Amplitudes and the value that means "none of it". The rise of PT3 is measured from
// the horse stance PT1 holds; a gesture's raise and thrust from the hold (PH2).
constexpr AmplitudeParam kAmplitudes[] = {
    {Poser::PT2, "depth", 0.0f},       // pelvis crouch (and a jump's anticipation dip)
    {Poser::PT3, "extension", 0.88f},  // pelvis rise above the horse stance
    {Poser::PT3, "lean", 0.0f},        // lean towards the target
    {Poser::PF2, "lift", 0.0f},        // knee lift
    {Poser::PF2, "tuck", 0.0f},        // the lifted foot drawn in
    {Poser::PH1, "height", 0.50f},     // rear up: the lion head raised above the hold
    {Poser::PH2, "drop", 0.0f},        // bow: below the hold
    {Poser::PH3, "swing", 0.0f},       // shake: sideways travel
    {Poser::PH4, "reach", 0.32f},      // bite: thrust beyond the hold
};

const PoserParam* find_param(Poser poser, std::string_view name) {
  for (const PoserParam& p : poser_params(poser)) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

// The routine item's span in seconds, from a generated report.
double span_of(const ItemReport& r) { return r.end - r.start; }

// The generation of a document as it stands (not its hand-edited keys): keys, the state
// before each item, and each item's report. ok false when it does not generate.
struct OldGeneration {
  bool ok = false;
  GeneratedRoutine g;
  std::vector<ItemReport> reports;
};
OldGeneration generate_old(const Performance& old, const Skeleton& skeleton) {
  OldGeneration out;
  Performance tmp = stage_of(old);
  tmp.routine = old.routine;
  if (generate_timeline(tmp, skeleton, &out.g.states)) return out;
  out.g.keys = std::move(tmp.timeline);
  out.reports = std::move(tmp.reports);
  out.ok = true;
  return out;
}

// regenerate_rhythm with old's generation already known (one generation fewer).
std::optional<Error> regenerate_from_old(const Performance& old, const OldGeneration& before, Performance& next,
                                                     const Skeleton& skeleton) {
  std::vector<KeyEdit> edits;
  if (before.ok) edits = diff_key_edits(old, before.g);
  const std::vector<ItemReport>& old_reports = before.reports;
  std::vector<ChoreographyState> states;
  if (auto e = generate_timeline(next, skeleton, &states)) return e;
  if (edits.empty()) {
    next.edits.clear();
    return std::nullopt;
  }
  GeneratedRoutine fresh;
  fresh.keys = next.timeline;
  fresh.states = states;
  for (const KeyEdit& e : edits) {
    const size_t t = static_cast<size_t>(e.track);
    const size_t base = e.item < 0 ? 0 : states[static_cast<size_t>(e.item)].keys[t];
    const size_t end = e.item < 0 ? states[0].keys[t] : states[static_cast<size_t>(e.item) + 1].keys[t];
    const size_t k = base + static_cast<size_t>(e.key);
    auto& keys = next.timeline.tracks[t].keys;
    double scale = 1.0;
    if (e.item >= 0 && static_cast<size_t>(e.item) < old_reports.size() &&
        static_cast<size_t>(e.item) < next.reports.size() && span_of(old_reports[static_cast<size_t>(e.item)]) > 0.0) {
      scale = span_of(next.reports[static_cast<size_t>(e.item)]) / span_of(old_reports[static_cast<size_t>(e.item)]);
    }
    if (k < end && k < keys.size()) {
      const Key edited = apply_key_edit(keys[k], e, scale);
      if ((k == 0 || edited.time > keys[k - 1].time) && (k + 1 >= keys.size() || edited.time < keys[k + 1].time)) {
        keys[k] = edited;
      }
    }
  }
  next.edits = diff_key_edits(next, fresh);
  return std::nullopt;
}

// Gives each item with beats == 0 the beats it lasts in `reports` (a generation at `tempo`).
void pin_beats_from(std::vector<RoutineItem>& routine, const std::vector<ItemReport>& reports, const TempoMap& tempo) {
  for (size_t i = 0; i < routine.size() && i < reports.size(); ++i) {
    RoutineItem& item = routine[i];
    if (item.beats > 0.0) continue;
    item.beats = tempo.beat_at(reports[i].end) - tempo.beat_at(reports[i].start);
  }
}

}  // namespace

std::optional<Error> regenerate_rhythm(const Performance& old, Performance& next,
                                                          const Skeleton& skeleton) {
  return regenerate_from_old(old, generate_old(old, skeleton), next, skeleton);
}

// ---- tempo ---------------------------------------------------------------------------

TempoMap performance_tempo(const Performance& performance) {
  if (performance.tempo) return *performance.tempo;
  TempoSettings s;
  s.bpm = kDefaultBpm;
  return TempoMap(s);
}

double beats_to_seconds(const TempoMap& tempo, double t0, double beats) {
  const double b0 = tempo.beat_at(t0);
  const auto& changes = tempo.settings().changes;
  // A change strictly inside (b0, b0 + beats): the map's own conversion.
  const auto it = std::upper_bound(changes.begin(), changes.end(), b0,
                                   [](double b, const TempoChange& c) { return b < c.beat; });
  if (it != changes.end() && it->beat < b0 + beats) return tempo.time_at(b0 + beats) - t0;
  return beats * 60.0 / tempo.bpm_at_beat(b0);
}

// ---- exaggeration --------------------------------------------------------------------

std::span<const AmplitudeParam> amplitude_params() { return kAmplitudes; }

float item_exaggeration(const Performance& performance, const RoutineItem& item) {
  const float x = performance.exaggerate * item.exaggerate;
  if (!std::isfinite(x)) return 1.0f;
  return std::clamp(x, 0.0f, kMaxExaggeration);
}

void exaggerate_params(Poser poser, PoserParams& params, float x, std::string* clamped) {
  if (x == 1.0f) return;
  for (const AmplitudeParam& a : kAmplitudes) {
    if (a.poser != poser) continue;
    const PoserParam* p = find_param(poser, a.name);
    if (!p) continue;
    const std::string key(a.name);
    const auto it = params.find(key);
    const float value = it != params.end() ? it->second : p->value;
    const float wanted = a.neutral + (value - a.neutral) * x;
    const float kept = std::clamp(wanted, p->min, p->max);
    if (kept != wanted && clamped) {
      const std::string what = std::string(poser_name(poser)) + " " + key +
                               fmt::format(" {:.3g} -> {:.3g} (its ", wanted, kept) + (kept == p->max ? "largest)" : "least)");
      if (clamped->find(what) == std::string::npos) *clamped += (clamped->empty() ? "" : "; ") + what;
    }
    params[key] = kept;
  }
}

// ---- lengths in beats ------------------------------------------------------------------

std::optional<Error> pin_item_beats(Performance& performance, const Skeleton& skeleton) {
  Performance next = performance;
  if (auto e = generate_timeline(next, skeleton)) return e;
  pin_beats_from(next.routine, next.reports, performance_tempo(next));
  if (auto e = generate_timeline(next, skeleton)) return e;
  performance = std::move(next);
  return std::nullopt;
}

std::optional<Error> set_tempo(Performance& performance, const Skeleton& skeleton,
                                           std::optional<TempoMap> tempo) {
  // One generation of the routine as it stands serves the pinning (each item's length in
  // beats at the old tempo) and the hand edits (their keys and offsets), as the items'
  // lengths in beats do not change what the old tempo generates.
  const OldGeneration before = generate_old(performance, skeleton);
  if (!before.ok) {
    Performance check = performance;
    if (auto e = generate_timeline(check, skeleton)) return e;
  }
  Performance next = performance;
  pin_beats_from(next.routine, before.reports, performance_tempo(performance));
  next.tempo = std::move(tempo);
  if (auto e = regenerate_from_old(performance, before, next, skeleton)) return e;
  performance = std::move(next);
  return std::nullopt;
}

// ---- land on the beat -----------------------------------------------------------------

namespace {

// The flight of the given arc at v0, or nullopt when it cannot make the jump (or would
// reach a higher landing still rising).
std::optional<double> flight_at(double distance, double rise, double v0, bool high, double g) {
  JumpSolution sol;
  JumpJob job{distance, rise, static_cast<float>(v0), g, &sol};
  if (!job.run()) return std::nullopt;
  const JumpArc& arc = high ? sol.high : sol.low;
  if (rise > 0.0 && arc.apex_time >= arc.flight_time) return std::nullopt;
  return arc.flight_time;
}

}  // namespace

BeatLanding land_on_beat(const Performance& perf, size_t index, float max_v0) {
  BeatLanding out;
  if (index >= perf.routine.size() || perf.routine[index].kind != RoutineItem::Kind::jump) {
    out.why = "routine[" + std::to_string(index) + "] is not a jump";
    return out;
  }
  const JumpSpan* span = nullptr;
  for (const JumpSpan& j : perf.timeline.jumps) {
    if (j.routine_index == static_cast<int>(index)) span = &j;
  }
  if (!span) {
    out.why = "routine[" + std::to_string(index) + "] has no generated jump (generate the routine first)";
    return out;
  }
  // R and the rise from the pelvis keys at take-off and landing (the arc's ends).
  const auto& pelvis = perf.timeline.track(TrackId::pelvis).keys;
  const TrackValue p0 = evaluate_track(pelvis, span->takeoff, perf.g);
  const TrackValue p1 = evaluate_track(pelvis, span->landing, perf.g);
  const double distance = std::hypot(double(p1.position.x) - p0.position.x, double(p1.position.z) - p0.position.z);
  const double rise = double(p1.position.y) - double(p0.position.y);
  JumpSolution sol;
  JumpJob least{distance, rise, max_v0, perf.g, &sol};
  if (!(max_v0 > 0.0f) || !least.run()) {
    out.why = fmt::format("no v0 up to {:.2f} m/s makes this jump ({:.2f} m, rise {:.2f} m)", max_v0, distance, rise);
    return out;
  }
  // The flight of each arc over v0 in [least, max] (the low arc shortens with v0, the
  // high one lengthens; a low arc reaching a higher pole still rising is no flight):
  // sampled, then each bracket of a target bisected.
  constexpr int kSamples = 512;
  const double v_least = sol.least_v0 * (1.0 + 1e-6);
  struct Sample {
    double v0;
    std::optional<double> flight;
  };
  std::array<std::vector<Sample>, 2> arcs;
  double shortest = 1e300, longest = -1.0;
  for (int arc = 0; arc < 2; ++arc) {
    for (int k = 0; k <= kSamples; ++k) {
      const double v = v_least + (double(max_v0) - v_least) * k / kSamples;
      const auto f = flight_at(distance, rise, v, arc == 1, perf.g);
      arcs[static_cast<size_t>(arc)].push_back({v, f});
      if (f) {
        shortest = std::min(shortest, *f);
        longest = std::max(longest, *f);
      }
    }
  }
  if (longest < 0.0) {
    out.why = fmt::format("no v0 up to {:.2f} m/s makes this jump without reaching the pole still rising", max_v0);
    return out;
  }
  const TempoMap tempo = performance_tempo(perf);
  const double first_beat = std::ceil(tempo.beat_at(span->takeoff + shortest) - 1e-9);
  for (double beat = first_beat; beat < first_beat + 4.0; beat += 1.0) {
    const double target = tempo.time_at(beat) - span->takeoff;
    if (target > longest + 1e-9) break;
    for (int arc = 0; arc < 2; ++arc) {
      const std::vector<Sample>& samples = arcs[static_cast<size_t>(arc)];
      for (size_t k = 0; k + 1 < samples.size(); ++k) {
        const Sample &a = samples[k], &b = samples[k + 1];
        if (!a.flight || !b.flight) continue;
        if ((*a.flight - target) * (*b.flight - target) > 0.0) continue;
        double lo = a.v0, hi = b.v0;
        const bool rising = *b.flight > *a.flight;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          const auto f = flight_at(distance, rise, mid, arc == 1, perf.g);
          if (!f) break;
          if ((*f < target) == rising) {
            lo = mid;
          } else {
            hi = mid;
          }
        }
        const double v = 0.5 * (lo + hi);
        const auto f = flight_at(distance, rise, v, arc == 1, perf.g);
        if (!f || std::fabs(*f - target) > 1e-6) continue;
        out.ok = true;
        out.v0 = static_cast<float>(v);
        out.high_arc = arc == 1;
        out.flight = *f;
        out.beat_time = tempo.time_at(beat);
        out.landing = span->takeoff + *f;
        return out;
      }
    }
  }
  out.why = fmt::format("no v0 up to {:.2f} m/s lands on a beat: the next beat is {:.3f} s after take-off, flights of {:.3f} to ",
                max_v0, tempo.time_at(first_beat) - span->takeoff, shortest) +
            fmt::format("{:.3f} s are possible", longest);
  return out;
}

BeatLanding apply_land_on_beat(Performance& performance, const Skeleton& skeleton, size_t index, float max_v0) {
  BeatLanding l = land_on_beat(performance, index, max_v0);
  if (!l.ok) return l;
  Performance next = performance;
  RoutineItem& item = next.routine[index];
  item.jump.v0 = l.v0;
  item.jump.high_arc = l.high_arc;
  if (auto e = generate_timeline(next, skeleton)) {
    l.ok = false;
    l.why = e->message;
    return l;
  }
  if (index < next.reports.size() && std::fabs(next.reports[index].accent - l.beat_time) > 1e-6 && item.beats > 0.0) {
    // A length in beats rescales the ground phases around the new flight: pin the
    // landing to the beat instead.
    const TempoMap tempo = performance_tempo(next);
    const ItemReport& r = next.reports[index];
    const double accent = tempo.beat_at(l.beat_time) - tempo.beat_at(r.start);
    item.timing.accent = accent;
    item.beats = std::max(item.beats, accent + (tempo.beat_at(r.end) - tempo.beat_at(r.accent)));
    if (auto e = generate_timeline(next, skeleton)) {
      l.ok = false;
      l.why = e->message;
      return l;
    }
  }
  l.landing = next.reports[index].accent;
  performance = std::move(next);
  return l;
}

// ---- fit to the drum -------------------------------------------------------------------

double worst_contact_offset(const Performance& performance, std::span<const double> beats) {
  double worst = 0.0;
  if (beats.empty()) return worst;
  for (const ItemReport& r : performance.reports) {
    for (double c : r.contacts) {
      const auto it = std::lower_bound(beats.begin(), beats.end(), c);
      double d = 1e300;
      if (it != beats.end()) d = std::min(d, *it - c);
      if (it != beats.begin()) d = std::min(d, c - *(it - 1));
      worst = std::max(worst, d);
    }
  }
  return worst;
}

TempoSettings tempo_through_beats(std::span<const double> beats, int beats_per_bar, double tolerance) {
  TempoSettings s;
  s.beats_per_bar = std::clamp(beats_per_bar, 1, kMaxBeatsPerBar);
  if (beats.size() < 2) return s;
  s.first_beat = beats[0];
  // Each segment runs from a beat (at the map's time for it) at a period that fits the
  // most beats after it, all within the tolerance (the intersection of each beat's
  // interval of periods).
  size_t seg = 0;
  double seg_time = beats[0];
  while (seg + 1 < beats.size()) {
    double lo = 0.0, hi = std::numeric_limits<double>::infinity();
    size_t j = seg + 1;
    for (; j < beats.size(); ++j) {
      const double n = static_cast<double>(j - seg);
      const double jlo = std::max(lo, (beats[j] - tolerance - seg_time) / n);
      const double jhi = std::min(hi, (beats[j] + tolerance - seg_time) / n);
      if (jlo > jhi) break;
      lo = jlo, hi = jhi;
    }
    const size_t last = j - 1;  // beats seg..last fit one period
    // Of those periods, the one that ends the segment nearest the drum's beat there, so
    // the next segment starts with the whole tolerance.
    const double period = std::clamp((beats[last] - seg_time) / static_cast<double>(last - seg), lo, hi);
    const double bpm = std::clamp(60.0 / period, kMinBpm, kMaxBpm);
    if (seg == 0) {
      s.bpm = bpm;
    } else if (bpm != (s.changes.empty() ? s.bpm : s.changes.back().bpm)) {
      s.changes.push_back({static_cast<double>(seg), bpm});
    }
    seg_time += static_cast<double>(last - seg) * 60.0 / bpm;
    seg = last;
  }
  return s;
}

namespace {

// The beats a fit accepts: at least two, increasing, each gap a tempo of 20 to 400 BPM.
std::optional<Error> check_fit_beats(std::span<const double> beats) {
  if (beats.size() < 2) return Error("fit to the drum needs at least two beats, got " + std::to_string(beats.size()));
  for (size_t k = 0; k + 1 < beats.size(); ++k) {
    const double gap = beats[k + 1] - beats[k];
    if (!(gap > 0.0) || !std::isfinite(gap)) {
      return Error(fmt::format("beat {:.0f} ({:.3f} s) does not come after the one before it", double(k + 1), beats[k + 1]));
    }
    if (60.0 / gap < kMinBpm || 60.0 / gap > kMaxBpm) {
      return Error(fmt::format("beats {:.0f} and {:.0f} are {:.3f} s apart: a tempo outside 20 to 400 BPM", double(k),
                               double(k + 1), gap));
    }
  }
  return std::nullopt;
}

// A body item's plan in whole beats: the beats before its accent and after it (a stand:
// its whole length), as designed and at the least the posers allow (phases at most twice
// as fast, a jump's flight and 0.15 s before its landing, a beat after).
struct FitPlan {
  size_t index;
  bool stand;
  double pre, post;  // as designed, whole beats
  double least_pre, least_post;
};

std::vector<FitPlan> plan_fit(const Performance& performance, const Performance& design, const TempoMap& tempo) {
  std::vector<FitPlan> plans;
  for (size_t i = 0; i < performance.routine.size(); ++i) {
    if (performance.routine[i].kind == RoutineItem::Kind::gesture) continue;  // the hands run alongside
    const ItemReport& d = design.reports[i];
    const double spb = 60.0 / tempo.bpm_at_time(std::max(d.start, tempo.time_at(0.0)));
    const double length_b = (d.end - d.start) / spb;
    FitPlan p{i, d.accent < 0.0, 0.0, 0.0, 0.0, 0.0};
    if (p.stand) {
      p.pre = std::max(1.0, std::round(length_b));
      p.least_pre = std::max(1.0, std::ceil(0.5 * length_b));
    } else {
      const double pre_b = (d.accent - d.start) / spb, post_b = (d.end - d.accent) / spb;
      const double least = std::max(0.5 * pre_b, (d.flight + 0.15) / spb);
      p.pre = std::max(std::ceil(least - 1e-9), std::round(pre_b));
      p.least_pre = std::max(1.0, std::ceil(least - 1e-9));
      p.post = std::max(1.0, std::round(post_b));
      p.least_post = 1.0;
    }
    plans.push_back(p);
  }
  return plans;
}

// Where plan k ends, starting at beat `start`: a stand on a whole beat, else the accent on
// the first whole beat (beat 0 or later) its least length reaches, then its beats after.
// `accent` (may be null) gets the accent's beat.
double plan_end(const FitPlan& p, size_t k, double start, double* accent = nullptr) {
  if (p.stand) {
    double end = std::max(std::round(start + p.pre), std::ceil(start + p.least_pre - 1e-9));
    if (k == 0 && end < 0.0) end = 0.0;
    return end;
  }
  double a = std::max(0.0, std::round(start + p.pre));
  while (a - start < p.least_pre - 1e-9) a += 1.0;
  if (accent) *accent = a;
  return a + p.post;
}

double fitted_end(const std::vector<FitPlan>& plans, double start_beat) {
  double end = start_beat;
  for (size_t k = 0; k < plans.size(); ++k) end = plan_end(plans[k], k, end);
  return end;
}

// Keeps the routine inside the recording: while it would end after `last_beat`, takes a
// beat from the item furthest above its least length (relative to its design), until it
// fits or none can give one. Returns the beat it then ends on.
double shorten_to_fit(std::vector<FitPlan>& plans, double start_beat, double last_beat) {
  double end_beat = fitted_end(plans, start_beat);
  while (end_beat > last_beat + 1e-9) {
    FitPlan* give = nullptr;
    bool from_pre = true;
    double most = 0.0;
    for (FitPlan& p : plans) {
      const double designed = p.pre + p.post;
      if (p.pre - 1.0 >= p.least_pre - 1e-9 && (p.pre - p.least_pre) / designed > most) {
        most = (p.pre - p.least_pre) / designed;
        give = &p;
        from_pre = true;
      }
      if (!p.stand && p.post - 1.0 >= p.least_post - 1e-9 && (p.post - p.least_post) / designed > most) {
        most = (p.post - p.least_post) / designed;
        give = &p;
        from_pre = false;
      }
    }
    if (!give) break;
    (from_pre ? give->pre : give->post) -= 1.0;
    const double shorter = fitted_end(plans, start_beat);
    if (shorter >= end_beat) {
      // Rounding kept the length: make that beat unavailable and look again.
      (from_pre ? give->least_pre : give->least_post) = (from_pre ? give->pre : give->post) + 1.0;
      (from_pre ? give->pre : give->post) += 1.0;
      continue;
    }
    end_beat = shorter;
  }
  return end_beat;
}

// Sets the items of `next` to the plans' lengths and accents from `start_beat`, and each
// gesture to whole beats alongside the body item it starts with: its designed length, but
// ending by the drum's last beat when at least half of it fits there.
void apply_fit(Performance& next, const Performance& design, const TempoMap& tempo, const std::vector<FitPlan>& plans,
               double start_beat, double last_beat, FitReport& out) {
  double start = start_beat;
  size_t gesture_from = 0;  // the gestures before plans[k] start with it
  auto fit_gestures = [&](size_t until, double at) {
    for (; gesture_from < until; ++gesture_from) {
      RoutineItem& g = next.routine[gesture_from];
      if (g.kind != RoutineItem::Kind::gesture) continue;
      const ItemReport& d = design.reports[gesture_from];
      const double length_b = (d.end - d.start) * tempo.bpm_at_beat(std::max(at, 0.0)) / 60.0;
      double beats_g = std::max(1.0, std::round(length_b));
      if (at + beats_g > last_beat + 1e-9 && last_beat - at >= std::max(1.0, std::ceil(0.5 * length_b))) {
        beats_g = std::floor(last_beat - at + 1e-9);
      }
      g.beats = beats_g;
      g.timing = ItemTiming{};
      out.overrun_beats = std::max(out.overrun_beats, at + beats_g - last_beat);
    }
  };
  for (size_t k = 0; k < plans.size(); ++k) {
    const FitPlan& p = plans[k];
    RoutineItem& item = next.routine[p.index];
    fit_gestures(p.index, start);
    item.timing = ItemTiming{};
    double accent = 0.0;
    const double end = plan_end(p, k, start, &accent);
    if (!p.stand) {
      item.timing.accent = accent - start;
      ++out.items;
    }
    item.beats = end - start;
    start = end;
  }
  fit_gestures(next.routine.size(), start);
}

// The worst contact of a generated performance from the drum's beats, counting the beats
// inside the recording only: contacts after its last beat (half a beat of slack) are
// counted apart, not measured against invented beats.
void measure_fit(const Performance& next, std::span<const double> beats, FitReport& out) {
  const double slack = 0.5 * (beats[beats.size() - 1] - beats[beats.size() - 2]);
  for (const ItemReport& r : next.reports) {
    for (double c : r.contacts) {
      if (c > beats.back() + slack) {
        ++out.contacts_after;
        continue;
      }
      const auto it = std::lower_bound(beats.begin(), beats.end(), c);
      double d = 1e300;
      if (it != beats.end()) d = std::min(d, *it - c);
      if (it != beats.begin()) d = std::min(d, c - *(it - 1));
      out.worst = std::max(out.worst, d);
    }
  }
  out.outlasts = std::max(0.0, next.timeline.duration() - beats.back());
}

}  // namespace

FitReport fit_to_beats(Performance& performance, const Skeleton& skeleton, std::span<const double> beats) {
  FitReport out;
  if (auto bad = check_fit_beats(beats)) {
    out.error = std::move(bad);
    return out;
  }
  // The tempo map through the beats: beat k of the map within kBeatTolerance of beats[k],
  // a new tempo only where no one tempo keeps the next beat within it. So a steady drum
  // is one tempo and a ramp a run of tempo changes where it ramps; the map's beats stay
  // far inside half a frame of the drum's.
  constexpr double kBeatTolerance = 5e-3;
  const TempoSettings s = tempo_through_beats(
      beats, performance.tempo ? performance.tempo->settings().beats_per_bar : 4, kBeatTolerance);
  if (s.changes.size() > kMaxTempoChanges) {
    out.error = "fit to the drum: more than " + std::to_string(kMaxTempoChanges) + " tempo changes";
    return out;
  }
  if (auto bad = check_tempo(s)) {
    out.error = "fit to the drum: " + bad->message;
    return out;
  }
  const TempoMap tempo(s);
  out.tempo_changes = s.changes.size();

  // The design's phases at that tempo: each item at its default length and timing.
  Performance design = performance;
  design.tempo = tempo;
  for (RoutineItem& item : design.routine) {
    item.beats = 0.0;
    item.timing = ItemTiming{};
  }
  if (auto e = generate_timeline(design, skeleton)) {
    out.error = e->message;
    return out;
  }
  std::vector<FitPlan> plans = plan_fit(performance, design, tempo);
  const double start_beat = tempo.beat_at(design.reports.empty() ? 0.0 : design.reports[0].start);
  const double last_beat = static_cast<double>(beats.size() - 1);
  const double end_beat = shorten_to_fit(plans, start_beat, last_beat);
  out.overrun_beats = std::max(0.0, end_beat - last_beat);
  Performance next = performance;
  next.tempo = tempo;
  apply_fit(next, design, tempo, plans, start_beat, last_beat, out);
  if (auto e = generate_timeline(next, skeleton)) {
    out.error = e->message;
    out.items = 0;
    return out;
  }
  measure_fit(next, beats, out);
  next.edits.clear();
  performance = std::move(next);
  return out;
}

}  // namespace meihua
