#include "core/rhythm/tempo.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <stdexcept>

namespace meihua {
namespace {

TempoMap with_changes() {
  TempoSettings s;
  s.bpm = 120.0;        // 0.5 s a beat
  s.first_beat = 0.25;
  s.beats_per_bar = 4;
  s.changes = {{8.0, 60.0}, {10.5, 150.0}};  // 1 s a beat from beat 8, 0.4 s from 10.5
  return TempoMap(s);
}

TEST(Tempo, DefaultIs120BpmFromZero) {
  const TempoMap m;
  EXPECT_DOUBLE_EQ(m.time_at(0.0), 0.0);
  EXPECT_DOUBLE_EQ(m.time_at(4.0), 2.0);
  EXPECT_DOUBLE_EQ(m.beat_at(1.25), 2.5);
  EXPECT_DOUBLE_EQ(m.bpm_at_time(100.0), 120.0);
  EXPECT_EQ(m.settings().beats_per_bar, 4);
}

TEST(Tempo, TimesAcrossTempoChanges) {
  const TempoMap m = with_changes();
  EXPECT_DOUBLE_EQ(m.time_at(0.0), 0.25);
  EXPECT_DOUBLE_EQ(m.time_at(8.0), 0.25 + 8 * 0.5);         // 4.25
  EXPECT_DOUBLE_EQ(m.time_at(9.0), 5.25);                   // one 60 BPM beat later
  EXPECT_DOUBLE_EQ(m.time_at(10.5), 6.75);
  EXPECT_DOUBLE_EQ(m.time_at(12.5), 6.75 + 2 * 0.4);
  EXPECT_DOUBLE_EQ(m.bpm_at_beat(7.999), 120.0);
  EXPECT_DOUBLE_EQ(m.bpm_at_beat(8.0), 60.0);
  EXPECT_DOUBLE_EQ(m.bpm_at_time(6.75), 150.0);
  EXPECT_DOUBLE_EQ(m.beat_seconds_at(11.0), 0.4);
  // Before the first beat: negative beats at the starting tempo.
  EXPECT_DOUBLE_EQ(m.time_at(-1.0), -0.25);
  EXPECT_DOUBLE_EQ(m.beat_at(0.0), -0.5);
}

TEST(Tempo, RoundTripsBothWays) {
  const TempoMap m = with_changes();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> beats(-20.0, 40.0);
  for (int i = 0; i < 2000; ++i) {
    const double b = beats(rng);
    EXPECT_NEAR(m.beat_at(m.time_at(b)), b, 1e-12) << b;
    const double t = m.time_at(b);
    EXPECT_NEAR(m.time_at(m.beat_at(t)), t, 1e-12) << t;
  }
  // Monotonic: a later beat is a later time.
  double previous = -std::numeric_limits<double>::infinity();
  for (double b = -4.0; b < 20.0; b += 0.01) {
    const double t = m.time_at(b);
    EXPECT_GT(t, previous);
    previous = t;
  }
}

TEST(Tempo, BarBeatLabels) {
  const TempoMap m = with_changes();
  EXPECT_EQ(m.bar_beat(0.0), (BarBeat{1, 1, 0.0}));
  EXPECT_EQ(m.bar_beat(3.0), (BarBeat{1, 4, 0.0}));
  EXPECT_EQ(m.bar_beat(4.0), (BarBeat{2, 1, 0.0}));
  EXPECT_EQ(m.bar_beat(-1.0), (BarBeat{0, 4, 0.0}));
  EXPECT_EQ(m.bar_beat(-4.0), (BarBeat{0, 1, 0.0}));
  EXPECT_EQ(m.bar_beat(-5.0), (BarBeat{-1, 4, 0.0}));
  EXPECT_EQ(m.label(5.0), "2.2");
  EXPECT_EQ(m.label(5.5), "2.2+1/2");
  EXPECT_EQ(m.label(6.0 + 1.0 / 3.0), "2.3+1/3");
  EXPECT_EQ(m.label(6.0 + 2.0 / 3.0), "2.3+2/3");
  EXPECT_EQ(m.label(6.75), "2.3+3/4");
  EXPECT_EQ(m.label(6.37), "2.3+0.37");
  // Rounding noise just under a beat reads as that beat.
  EXPECT_EQ(m.label(8.0 - 1e-12), "3.1");
  EXPECT_EQ(m.label(m.beat_at(m.time_at(11.0))), "3.4");
  EXPECT_DOUBLE_EQ(m.bar_start_beat(3), 8.0);
  TempoSettings three;
  three.beats_per_bar = 3;
  EXPECT_EQ(TempoMap(three).label(7.0), "3.2");
}

TEST(Tempo, SnapsToBeatsAndSubBeats) {
  TempoSettings s;
  s.bpm = 60.0;  // one second a beat
  s.first_beat = 1.0;
  const TempoMap m(s);
  EXPECT_DOUBLE_EQ(m.snap(2.4), 2.0);
  EXPECT_DOUBLE_EQ(m.snap(2.6), 3.0);
  EXPECT_DOUBLE_EQ(m.snap(2.4, 2), 2.5);
  EXPECT_DOUBLE_EQ(m.snap(2.2, 2), 2.0);
  EXPECT_NEAR(m.snap(2.3, 3), 2.0 + 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(m.snap(2.9, 3), 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.snap(2.3, 4), 2.25);
  EXPECT_DOUBLE_EQ(m.snap(2.38, 4), 2.5);
  EXPECT_DOUBLE_EQ(m.snap_beat(2.38, 4), 1.5);
  // Before the first beat too.
  EXPECT_DOUBLE_EQ(m.snap(0.3), 0.0);
  EXPECT_DOUBLE_EQ(m.snap(-0.6), -1.0);
  // Snapping a snapped time changes nothing.
  for (int d = 1; d <= 4; ++d) {
    for (double t = -2.0; t < 6.0; t += 0.037) {
      const double once = m.snap(t, d);
      EXPECT_NEAR(m.snap(once, d), once, 1e-12);
      EXPECT_LE(std::fabs(once - t), 0.5 / d + 1e-12);
    }
  }
  EXPECT_THROW(m.snap(1.0, 0), std::invalid_argument);
  EXPECT_THROW(m.snap(1.0, 5), std::invalid_argument);
}

TEST(Tempo, SnapAroundATempoChangeIsNearestInTime) {
  TempoSettings s;
  s.bpm = 60.0;                 // beats 0..4 take 1 s each
  s.changes = {{4.0, 240.0}};   // then 0.25 s each
  const TempoMap m(s);
  // 3.7 s is beat 3.7: beat 4 (at 4 s) is 0.3 s away, beat 3 is 0.7 s away.
  EXPECT_DOUBLE_EQ(m.snap(3.7), 4.0);
  // 4.1 s is beat 4.4: beat 4 (4 s) is 0.1 s away, beat 5 (4.25 s) 0.15 s.
  EXPECT_DOUBLE_EQ(m.snap(4.1), 4.0);
  EXPECT_DOUBLE_EQ(m.snap(4.2), 4.25);
}

TEST(Tempo, GridLinesMarkBarsAndSubBeats) {
  TempoSettings s;
  s.bpm = 120.0;
  s.first_beat = 0.1;
  s.beats_per_bar = 3;
  const TempoMap m(s);
  const auto beats = m.grid(0.0, 3.1);
  ASSERT_EQ(beats.size(), 7u);  // 0.1, 0.6, ..., 3.1
  EXPECT_DOUBLE_EQ(beats.front().time, 0.1);
  EXPECT_TRUE(beats[0].bar);
  EXPECT_FALSE(beats[1].bar);
  EXPECT_TRUE(beats[3].bar);
  EXPECT_DOUBLE_EQ(beats.back().time, 3.1);
  for (const GridLine& g : beats) EXPECT_TRUE(g.whole);
  const auto halves = m.grid(0.0, 1.1, 2);
  ASSERT_EQ(halves.size(), 5u);  // 0.1, 0.35, 0.6, 0.85, 1.1
  EXPECT_TRUE(halves[0].whole);
  EXPECT_FALSE(halves[1].whole);
  EXPECT_FALSE(halves[1].bar);
  EXPECT_EQ(m.grid(0.0, 1000.0, 4, 10).size(), 10u);
  EXPECT_TRUE(m.grid(2.0, 1.0).empty());
  EXPECT_TRUE(m.grid(0.0, std::numeric_limits<double>::infinity()).empty());
}

TEST(Tempo, BadValuesAreRefused) {
  auto problem = [](TempoSettings s) { return check_tempo(s); };
  TempoSettings s;
  EXPECT_FALSE(problem(s));
  s.bpm = 0.0;
  EXPECT_EQ(problem(s)->pointer, "/tempo/bpm");
  s.bpm = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(problem(s)->pointer, "/tempo/bpm");
  s.bpm = kMaxBpm + 1;
  EXPECT_EQ(problem(s)->pointer, "/tempo/bpm");
  EXPECT_THROW(TempoMap{s}, std::invalid_argument);
  s = {};
  s.first_beat = std::numeric_limits<double>::infinity();
  EXPECT_EQ(problem(s)->pointer, "/tempo/first_beat");
  s = {};
  s.beats_per_bar = 0;
  EXPECT_EQ(problem(s)->pointer, "/tempo/beats_per_bar");
  s.beats_per_bar = kMaxBeatsPerBar + 1;
  EXPECT_EQ(problem(s)->pointer, "/tempo/beats_per_bar");
  s = {};
  s.changes = {{0.0, 100.0}};
  EXPECT_EQ(problem(s)->pointer, "/tempo/changes/0/beat");
  s.changes = {{4.0, 100.0}, {4.0, 90.0}};
  EXPECT_EQ(problem(s)->pointer, "/tempo/changes/1/beat");
  EXPECT_NE(problem(s)->message.find("increasing"), std::string::npos);
  s.changes = {{4.0, 100.0}, {2.0, 90.0}};
  EXPECT_EQ(problem(s)->pointer, "/tempo/changes/1/beat");
  s.changes = {{4.0, 100.0}, {8.0, 5.0}};
  EXPECT_EQ(problem(s)->pointer, "/tempo/changes/1/bpm");
  EXPECT_THROW(TempoMap{s}, std::invalid_argument);
  s.changes.assign(kMaxTempoChanges + 1, TempoChange{});
  EXPECT_EQ(problem(s)->pointer, "/tempo/changes");
}

TEST(Tempo, ManyChangesStayConsistent) {
  TempoSettings s;
  s.bpm = 90.0;
  for (int i = 1; i <= 500; ++i) s.changes.push_back({i * 2.0, 60.0 + (i * 37) % 200});
  const TempoMap m(s);
  double t = 0.0;
  for (int b = 0; b < 1000; ++b) {
    EXPECT_NEAR(m.time_at(b), t, 1e-9);
    t += 60.0 / m.bpm_at_beat(b + 0.5);
  }
}

}  // namespace
}  // namespace meihua
