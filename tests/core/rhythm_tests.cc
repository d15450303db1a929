// The rhythm controls: lengths in beats and tempo changes, exaggeration and its clamps,
// the timing of an item's phases, landing on the beat, fitting to a drum's beats, and
// the file's new fields.
#include "core/rhythm/rhythm.h"

#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace meihua {
namespace {

const Skeleton& skeleton() {
  static const Skeleton sk;
  return sk;
}

TempoMap tempo(double bpm, double first_beat = 0.0) {
  TempoSettings s;
  s.bpm = bpm;
  s.first_beat = first_beat;
  return TempoMap(s);
}

// Every key of every track, with the item it belongs to (-1: the start keys).
struct OwnedKey {
  int item;
  size_t track, index;
  Key key;
};
std::vector<OwnedKey> owned_keys(Performance& p) {
  std::vector<ChoreographyState> states;
  EXPECT_EQ(generate_timeline(p, skeleton(), &states), std::nullopt);
  std::vector<OwnedKey> out;
  for (size_t t = 0; t < p.timeline.tracks.size(); ++t) {
    const auto& keys = p.timeline.tracks[t].keys;
    int item = -1;
    for (size_t k = 0; k < keys.size(); ++k) {
      while (item + 1 < static_cast<int>(p.routine.size()) && k >= states[static_cast<size_t>(item + 1)].keys[t]) ++item;
      out.push_back({item, t, k, keys[k]});
    }
  }
  return out;
}

bool same_keys(const Timeline& a, const Timeline& b) {
  for (size_t t = 0; t < a.tracks.size(); ++t) {
    const auto& x = a.tracks[t].keys;
    const auto& y = b.tracks[t].keys;
    if (x.size() != y.size()) return false;
    for (size_t k = 0; k < x.size(); ++k) {
      if (x[k].time != y[k].time || x[k].position != y[k].position || x[k].yaw != y[k].yaw ||
          x[k].ease.x1 != y[k].ease.x1 || x[k].ease.x2 != y[k].ease.x2 || x[k].interp != y[k].interp) {
        return false;
      }
    }
  }
  return true;
}

TEST(Rhythm, DefaultTempoAndExaggerationOneKeepTheKeys) {
  Performance plain = make_demo_routine();
  ASSERT_EQ(generate_timeline(plain, skeleton()), std::nullopt);
  Performance explicit_default = make_demo_routine();
  explicit_default.tempo = tempo(kDefaultBpm);
  explicit_default.exaggerate = 1.0f;
  ASSERT_EQ(generate_timeline(explicit_default, skeleton()), std::nullopt);
  EXPECT_TRUE(same_keys(plain.timeline, explicit_default.timeline));
  ASSERT_EQ(plain.reports.size(), plain.routine.size());
  for (const ItemReport& r : plain.reports) {
    EXPECT_LE(r.start, r.end);
    EXPECT_TRUE(r.clamp.empty()) << r.clamp;
  }
}

TEST(Rhythm, PinnedLengthsLastWhatTheDefaultsLasted) {
  Performance p = make_demo_routine();
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  const Performance before = p;
  ASSERT_EQ(pin_item_beats(p, skeleton()), std::nullopt);
  for (size_t i = 0; i < p.routine.size(); ++i) {
    EXPECT_GT(p.routine[i].beats, 0.0) << i;
    EXPECT_NEAR(p.reports[i].end, before.reports[i].end, 1e-9) << i;
  }
  for (size_t t = 0; t < p.timeline.tracks.size(); ++t) {
    ASSERT_EQ(p.timeline.tracks[t].keys.size(), before.timeline.tracks[t].keys.size());
    for (size_t k = 0; k < p.timeline.tracks[t].keys.size(); ++k) {
      EXPECT_NEAR(p.timeline.tracks[t].keys[k].time, before.timeline.tracks[t].keys[k].time, 1e-9);
    }
  }
}

// Halving the tempo doubles every item's length; every key keeps its phase in its item
// (a jump's flight is physics: its ground keys keep their phase in the ground phases,
// its flight keys their time after take-off) and every ease its handles.
TEST(Rhythm, HalvingTheTempoDoublesEveryItemAndKeepsPhases) {
  Performance p = make_demo_routine();
  p.tempo = tempo(120.0, 0.0);
  ASSERT_EQ(pin_item_beats(p, skeleton()), std::nullopt);
  const std::vector<OwnedKey> fast = owned_keys(p);
  const std::vector<ItemReport> fast_reports = p.reports;
  const std::vector<JumpSpan> fast_jumps = p.timeline.jumps;
  ASSERT_EQ(set_tempo(p, skeleton(), tempo(60.0, 0.0)), std::nullopt);
  const std::vector<OwnedKey> slow = owned_keys(p);
  ASSERT_EQ(fast.size(), slow.size());
  ASSERT_EQ(p.timeline.jumps.size(), fast_jumps.size());
  for (size_t i = 0; i < p.routine.size(); ++i) {
    const ItemReport &a = fast_reports[i], &b = p.reports[i];
    EXPECT_NEAR(b.end - b.start, 2.0 * (a.end - a.start), 1e-9) << "item " << i;
    EXPECT_NEAR(b.start, 2.0 * a.start, 1e-9) << "item " << i;
  }
  auto jump_of = [](const std::vector<JumpSpan>& jumps, int item) -> const JumpSpan* {
    for (const JumpSpan& j : jumps) {
      if (j.routine_index == item) return &j;
    }
    return nullptr;
  };
  size_t checked = 0;
  for (size_t n = 0; n < fast.size(); ++n) {
    const OwnedKey &a = fast[n], &b = slow[n];
    ASSERT_EQ(a.item, b.item);
    EXPECT_EQ(a.key.ease.x1, b.key.ease.x1);
    EXPECT_EQ(a.key.ease.y1, b.key.ease.y1);
    EXPECT_EQ(a.key.ease.x2, b.key.ease.x2);
    EXPECT_EQ(a.key.ease.y2, b.key.ease.y2);
    if (a.item < 0) continue;
    const ItemReport &ra = fast_reports[static_cast<size_t>(a.item)], &rb = p.reports[static_cast<size_t>(a.item)];
    const JumpSpan* ja = jump_of(fast_jumps, a.item);
    const JumpSpan* jb = jump_of(p.timeline.jumps, a.item);
    auto phase = [](double t, double t0, double t1) { return (t - t0) / (t1 - t0); };
    if (!ja) {
      EXPECT_NEAR(phase(b.key.time, rb.start, rb.end), phase(a.key.time, ra.start, ra.end), 1e-9)
          << "item " << a.item << " track " << a.track << " key " << a.index;
    } else {
      ASSERT_TRUE(jb);
      EXPECT_NEAR(jb->landing - jb->takeoff, ja->landing - ja->takeoff, 1e-9);  // the flight is physics
      if (a.key.time <= ja->takeoff + 1e-9) {
        EXPECT_NEAR(phase(b.key.time, rb.start, jb->takeoff), phase(a.key.time, ra.start, ja->takeoff), 1e-9);
      } else if (a.key.time >= ja->landing - 1e-9) {
        EXPECT_NEAR(phase(b.key.time, jb->landing, rb.end), phase(a.key.time, ja->landing, ra.end), 1e-9);
      } else {
        EXPECT_NEAR(b.key.time - jb->takeoff, a.key.time - ja->takeoff, 1e-9);
      }
    }
    ++checked;
  }
  EXPECT_GT(checked, 100u);
  EXPECT_EQ(check_reach(p, skeleton(), 1.0 / 30.0), std::nullopt);
}

TEST(Rhythm, TempoChangesRetimeTheItemsAfterThem) {
  Performance p = make_demo_routine();
  ASSERT_EQ(pin_item_beats(p, skeleton()), std::nullopt);
  const std::vector<ItemReport> before = p.reports;
  TempoSettings s;
  s.bpm = 120.0;
  s.changes = {{16.0, 90.0}};  // from beat 16 (8 s) on, beats are 4/3 as long
  ASSERT_EQ(set_tempo(p, skeleton(), TempoMap(s)), std::nullopt);
  for (size_t i = 0; i < p.routine.size(); ++i) {
    if (before[i].end <= 8.0 - 1e-9) {
      EXPECT_NEAR(p.reports[i].end, before[i].end, 1e-9) << i;
    }
    if (before[i].start >= 8.0 + 1e-9 && p.routine[i].kind != RoutineItem::Kind::jump) {
      EXPECT_NEAR(p.reports[i].end - p.reports[i].start, (before[i].end - before[i].start) * 4.0 / 3.0, 1e-9) << i;
    }
  }
}

TEST(Rhythm, ExaggerationZeroAndTwoStayInReachOrReportTheClamp) {
  Performance designed = make_demo_routine();
  ASSERT_EQ(generate_timeline(designed, skeleton()), std::nullopt);
  // How much the pelvis moves up and down over the routine.
  auto travel = [](const Performance& p) {
    double sum = 0.0;
    const auto& keys = p.timeline.track(TrackId::pelvis).keys;
    for (size_t k = 1; k < keys.size(); ++k) sum += std::fabs(keys[k].position.y - keys[k - 1].position.y);
    return sum;
  };
  for (float x : {0.0f, 2.0f}) {
    Performance p = make_demo_routine();
    p.exaggerate = x;
    const auto error = generate_timeline(p, skeleton());
    ASSERT_EQ(error, std::nullopt) << "exaggeration " << x << ": " << error->message;
    EXPECT_EQ(check_reach(p, skeleton(), 1.0 / 30.0), std::nullopt);
    size_t clamped = 0;
    for (size_t i = 0; i < p.reports.size(); ++i) {
      const ItemReport& r = p.reports[i];
      if (r.exaggerate != x || !r.clamp.empty()) {
        EXPECT_FALSE(r.clamp.empty()) << "item " << i << " used " << r.exaggerate << " of " << x << " silently";
        ++clamped;
      }
    }
    if (x == 2.0f) {
      EXPECT_GT(travel(p), 1.2 * travel(designed));  // deeper crouches, higher rises
      EXPECT_GT(clamped, 0u);  // the demo's deep stances cannot all double
    } else {
      // Flat: no crouch below the stance, no lean (a step may need some to reach its pole:
      // reported).
      EXPECT_FALSE(same_keys(p.timeline, designed.timeline));
      EXPECT_LT(travel(p), 0.95 * travel(designed));  // jumps, the largest moves, keep their arcs
    }
  }
}

TEST(Rhythm, OneItemsExaggerationChangesOnlyThatItem) {
  Performance p = make_demo_routine();
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  size_t jump = 0;
  while (p.routine[jump].kind != RoutineItem::Kind::jump) ++jump;
  const Performance before = p;
  p.routine[jump].exaggerate = 1.5f;
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  EXPECT_EQ(p.reports[jump].exaggerate, 1.5f);
  // Before the jump nothing changed; its anticipation dip is deeper.
  const auto& a = before.timeline.track(TrackId::pelvis).keys;
  const auto& b = p.timeline.track(TrackId::pelvis).keys;
  float dip_a = 1e9f, dip_b = 1e9f;
  for (size_t k = 0; k < a.size() && k < b.size(); ++k) {
    if (a[k].time < before.reports[jump].start - 1e-9) {
      EXPECT_EQ(a[k].position, b[k].position);
    } else if (a[k].time <= before.timeline.jumps.front().takeoff + 1e-9 && a[k].poser == Poser::PT2) {
      dip_a = std::min(dip_a, a[k].position.y);
      dip_b = std::min(dip_b, b[k].position.y);
    }
  }
  EXPECT_LT(dip_b, dip_a - 0.01f);
}

TEST(Rhythm, ExaggerateParamsScalesAboutTheNeutralAndReportsRangeClamps) {
  PoserParams params;
  std::string clamped;
  exaggerate_params(Poser::PT2, params, 2.0f, &clamped);
  EXPECT_FLOAT_EQ(params.at("depth"), 0.20f);
  EXPECT_TRUE(clamped.empty());
  params = {{"depth", 0.5f}};
  exaggerate_params(Poser::PT2, params, 2.0f, &clamped);
  EXPECT_FLOAT_EQ(params.at("depth"), 0.6f);
  EXPECT_NE(clamped.find("PT2 depth"), std::string::npos) << clamped;
  params.clear();
  exaggerate_params(Poser::PH1, params, 0.0f, nullptr);
  EXPECT_FLOAT_EQ(params.at("height"), 0.50f);  // rear up flattened to the hold
  params.clear();
  exaggerate_params(Poser::PT1, params, 2.0f, nullptr);
  EXPECT_TRUE(params.empty());  // no amplitude there
}

TEST(Rhythm, TimingPutsTheAccentOnTheChosenBeatWithSwingAndHold) {
  Performance p = make_demo_routine();
  const auto step = std::find_if(p.routine.begin(), p.routine.end(),
                                 [](const RoutineItem& r) { return r.kind == RoutineItem::Kind::action && r.name != "AS1"; });
  ASSERT_NE(step, p.routine.end());
  p.routine = {*step};  // the first step, from the start stance
  p.tempo = tempo(100.0);  // 0.6 s a beat
  p.routine[0].beats = 6.0;
  p.routine[0].timing.accent = 3.0;
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  ASSERT_EQ(p.reports[0].contacts.size(), 1u);
  EXPECT_NEAR(p.reports[0].accent, 1.8, 1e-9);
  EXPECT_NEAR(p.reports[0].end, 3.6, 1e-9);
  p.routine[0].timing.swing = 0.25;
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  EXPECT_NEAR(p.reports[0].accent, 1.8 + 0.15, 1e-9);
  EXPECT_NEAR(p.reports[0].end, 3.6, 1e-9);
  // Weights: a hold as long as the rest.
  p.routine[0].timing = ItemTiming{};
  p.routine[0].timing.anticipation = 1.0;
  p.routine[0].timing.action = 1.0;
  p.routine[0].timing.reaction = 1.0;
  p.routine[0].timing.hold = 3.0;
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  EXPECT_NEAR(p.reports[0].end, 3.6, 1e-9);
  EXPECT_NEAR(p.timeline.duration(), 1.8, 1e-9);  // the last key, then the hold
  EXPECT_NEAR(p.reports[0].accent, 1.2, 1e-9);    // after anticipation and action
  // An accent past the end, a swing too far: one-line errors naming the item.
  p.routine[0].timing = ItemTiming{};
  p.routine[0].timing.accent = 7.0;
  auto e = generate_timeline(p, skeleton());
  ASSERT_TRUE(e);
  EXPECT_NE(e->message.find("routine[0]"), std::string::npos);
  EXPECT_NE(e->message.find("past the item's end"), std::string::npos) << e->message;
}

TEST(Rhythm, LandOnTheBeatPicksAV0OrSaysWhyNot) {
  Performance p = make_demo_routine();
  p.tempo = tempo(100.0, 0.2);
  ASSERT_EQ(generate_timeline(p, skeleton()), std::nullopt);
  size_t jumps = 0;
  for (size_t i = 0; i < p.routine.size(); ++i) {
    if (p.routine[i].kind != RoutineItem::Kind::jump) continue;
    Performance q = p;
    const BeatLanding l = apply_land_on_beat(q, skeleton(), i, 12.0f);
    ASSERT_TRUE(l.ok) << "item " << i << ": " << l.why;
    const TempoMap t = performance_tempo(q);
    const double beat = t.beat_at(q.reports[i].accent);
    EXPECT_NEAR(beat, std::round(beat), 1e-4) << "item " << i;
    EXPECT_NEAR(q.reports[i].accent, l.beat_time, 1e-4);
    EXPECT_LE(l.v0, 12.0f);
    ++jumps;
  }
  EXPECT_GE(jumps, 3u);
  size_t first_jump = 0;
  while (p.routine[first_jump].kind != RoutineItem::Kind::jump) ++first_jump;
  const BeatLanding none = land_on_beat(p, first_jump, 0.5f);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.why.find("no v0 up to 0.50 m/s"), std::string::npos) << none.why;
  EXPECT_EQ(none.why.find('\n'), std::string::npos);
  EXPECT_FALSE(land_on_beat(p, 0, 8.0f).ok);  // not a jump
}

TEST(Rhythm, AfterFitToTheDrumEveryContactIsWithinHalfAFrameOfABeat) {
  // A drummer at about 104 BPM who drifts a little, from 0.35 s.
  std::vector<double> beats;
  double t = 0.35;
  for (int k = 0; k < 200; ++k) {
    beats.push_back(t);
    t += 60.0 / 104.0 + 0.012 * std::sin(0.37 * k);
  }
  Performance p = make_demo_routine();
  const FitReport fit = fit_to_beats(p, skeleton(), beats);
  ASSERT_FALSE(fit.error) << fit.error->message;
  EXPECT_GT(fit.items, 10u);
  size_t contacts = 0;
  for (const ItemReport& r : p.reports) {
    for (double c : r.contacts) {
      EXPECT_GE(c, beats.front() - 1e-9);
      ++contacts;
    }
  }
  EXPECT_GT(contacts, 10u);
  EXPECT_LE(worst_contact_offset(p, beats), 0.5 / p.fps);
  EXPECT_LE(fit.worst, 0.5 / p.fps);
  EXPECT_EQ(check_reach(p, skeleton(), 1.0 / 30.0), std::nullopt);
  // Bad beat lists: one line, the performance unchanged.
  Performance q = make_demo_routine();
  const std::vector<double> backwards = {1.0, 2.0, 1.5};
  EXPECT_NE(message_of(fit_to_beats(q, skeleton(), backwards).error).find("does not come after"), std::string::npos);
  const std::vector<double> one = {1.0};
  EXPECT_TRUE(fit_to_beats(q, skeleton(), one).error.has_value());
  EXPECT_TRUE(q.timeline.tracks[0].keys.empty());
}

// A steady drum whose beats jitter inside the tolerance is one tempo, not a change every
// few beats; a drum shorter than the routine says by how many beats the routine
// overruns it, and its worst contact counts only the contacts inside the recording.
TEST(Rhythm, FitToASteadyShortDrumIsOneTempoAndSaysHowFarTheRoutineOverruns) {
  std::vector<double> beats;
  for (int k = 0; k < 24; ++k) beats.push_back(0.41 + 0.6 * k + 0.0003 * std::sin(1.7 * k));  // 100 BPM, 14 s
  Performance p = make_demo_routine();
  const FitReport fit = fit_to_beats(p, skeleton(), beats);
  ASSERT_FALSE(fit.error) << fit.error->message;
  ASSERT_TRUE(p.tempo);
  EXPECT_TRUE(p.tempo->settings().changes.empty()) << p.tempo->settings().changes.size() << " tempo changes";
  EXPECT_EQ(fit.tempo_changes, 0u);
  EXPECT_NEAR(p.tempo->settings().bpm, 100.0, 0.01);
  for (size_t k = 0; k < beats.size(); ++k) EXPECT_NEAR(p.tempo->time_at(static_cast<double>(k)), beats[k], 5e-3);
  EXPECT_GT(fit.outlasts, 10.0);  // the demo routine cannot be made as short as 14 s
  EXPECT_GT(fit.overrun_beats, 10.0);
  EXPECT_GT(fit.contacts_after, 0u);
  // The contacts inside the recording are on its beats; the worst counts only those.
  double worst = 0.0;
  size_t inside = 0;
  for (const ItemReport& r : p.reports) {
    for (double c : r.contacts) {
      if (c > beats.back() + 0.3) continue;
      double d = 1e300;
      for (double b : beats) d = std::min(d, std::fabs(b - c));
      worst = std::max(worst, d);
      ++inside;
    }
  }
  EXPECT_GT(inside, 3u);
  EXPECT_LE(worst, 0.5 / p.fps);
  EXPECT_LE(fit.worst, 0.5 / p.fps);
  EXPECT_NEAR(fit.worst, worst, 1e-9);
}

// ---- the file ------------------------------------------------------------------------

std::vector<std::string> error_lines(const PerformanceLoadResult& r) {
  std::vector<std::string> out;
  for (const PerformanceError& e : r.errors) out.push_back(e.to_string());
  return out;
}

TEST(RhythmFile, VersionOneSecondsBecomeBeatsAndGenerateTheSameKeys) {
  Performance p = make_demo_routine();
  p.routine[0].beats = 3.0;  // 1.5 s at the default tempo
  p.routine[2].exaggerate = 1.25f;
  p.routine[2].timing.accent = 2.0;
  p.routine[2].timing.swing = -0.125;
  p.routine[2].timing.hold = 0.5;
  p.exaggerate = 0.75f;
  const std::string text = performance_to_json(p);
  EXPECT_NE(text.find("\"version\": 2,"), std::string::npos);
  EXPECT_NE(text.find("\"beats\": 3"), std::string::npos);
  EXPECT_NE(text.find("\"rhythm\": {\"exaggerate\": 0.75}"), std::string::npos);
  EXPECT_NE(text.find("\"exaggerate\": 1.25, \"timing\": {\"hold\": 0.5, \"accent\": 2, \"swing\": -0.125}"),
            std::string::npos)
      << text.substr(0, 2000);
  const PerformanceLoadResult r = parse_performance(text, "v2.json");
  ASSERT_TRUE(r.ok()) << error_lines(r).front();
  EXPECT_EQ(r.performance->routine[2].timing, p.routine[2].timing);
  EXPECT_EQ(r.performance->exaggerate, 0.75f);
  EXPECT_EQ(performance_to_json(*r.performance), text);

  // The same routine as version 1 wrote it: a duration in seconds.
  std::string v1 = performance_to_json(make_demo_routine());
  v1.replace(v1.find("\"version\": 2"), 12, "\"version\": 1");
  const size_t first = v1.find("\"name\": \"", v1.find("\"routine\""));
  const size_t close = v1.find('}', first);
  v1.insert(close, ", \"duration\": 1.5");
  const PerformanceLoadResult old = parse_performance(v1, "v1.json");
  ASSERT_TRUE(old.ok()) << error_lines(old).front();
  EXPECT_EQ(old.performance->routine[0].beats, 3.0);
  Performance a = *old.performance;
  ASSERT_EQ(generate_timeline(a, skeleton()), std::nullopt);
  EXPECT_NEAR(a.reports[0].end - a.reports[0].start, 1.5, 1e-12);
  EXPECT_NE(performance_to_json(a).find("\"version\": 2,"), std::string::npos);
  // A version-1 file at 90 BPM: the seconds at its tempo.
  std::string v1_tempo = v1;
  v1_tempo.insert(v1_tempo.find("  \"poles\""), "  \"tempo\": {\"bpm\": 90},\n");
  const PerformanceLoadResult slow = parse_performance(v1_tempo, "v1t.json");
  ASSERT_TRUE(slow.ok()) << error_lines(slow).front();
  EXPECT_DOUBLE_EQ(slow.performance->routine[0].beats, 2.25);
  // Version 1 knows none of the new fields.
  std::string v1_new = v1;
  v1_new.insert(v1_new.find(", \"duration\": 1.5"), ", \"exaggerate\": 2");
  const auto lines = error_lines(parse_performance(v1_new, "v1n.json"));
  ASSERT_FALSE(lines.empty());
  EXPECT_NE(lines[0].find("/routine/0/exaggerate: unknown field \"exaggerate\""), std::string::npos) << lines[0];
}

TEST(RhythmFile, BadNewFieldsAreLocated) {
  const std::string head =
      "{\n  \"format\": \"meihua-performance\",\n  \"version\": 2,\n  \"rhythm\": {\"exaggerate\": 3},\n"
      "  \"poles\": [{\"id\": 0, \"x\": 0, \"z\": 0, \"height\": 1.2, \"radius\": 0.15}],\n"
      "  \"routine\": [\n"
      "    {\"kind\": \"action\", \"name\": \"AS1\", \"beats\": -1, \"exaggerate\": \"big\"},\n"
      "    {\"kind\": \"action\", \"name\": \"AS1\", \"duration\": 2, \"timing\": {\"swing\": 0.75, \"hold\": -1, \"beat\": 1}},\n"
      "    {\"kind\": \"action\", \"name\": \"AS1\", \"timing\": 4}\n"
      "  ]\n}\n";
  const auto lines = error_lines(parse_performance(head, "r.json"));
  const std::vector<std::string> expected = {
      "r.json:4:28: /rhythm/exaggerate: exaggeration must lie in [0, 2] (1 = as designed), got 3",
      "r.json:7:48: /routine/0/beats: length must be >= 0 beats (0: the posers' defaults), got -1",
      "r.json:7:66: /routine/0/exaggerate: expected a number, got string",
      "r.json:8:51: /routine/1/duration: unknown field \"duration\" (known: kind, name, left_pole, right_pole, beats, "
      "v0, high_arc, exaggerate, timing, params)",
      "r.json:8:74: /routine/1/timing/swing: swing must lie in [-0.5, 0.5] of a beat, got 0.75",
      "r.json:8:88: /routine/1/timing/hold: phase weight hold must lie in [0, 1e6], got -1",
      "r.json:8:100: /routine/1/timing/beat: unknown field \"beat\" (known: anticipation, action, reaction, hold, "
      "accent, swing)",
      "r.json:9:49: /routine/2/timing: expected the item's timing (a JSON object), got number",
  };
  EXPECT_EQ(lines, expected);
}

}  // namespace
}  // namespace meihua
