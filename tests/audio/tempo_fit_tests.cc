// A tempo map from tracked beats: one tempo for a steady drum, changes only where the
// drum changes, and every beat of the map within the tolerance of the drum's.
#include "audio/beats.h"
#include "audio/synth.h"
#include "audio/tempo_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace meihua::audio {
namespace {

double worst_error(const TempoSettings& s, const std::vector<double>& beats) {
  const TempoMap map(s);
  double worst = 0.0;
  for (size_t k = 0; k < beats.size(); ++k) worst = std::max(worst, std::fabs(map.time_at(static_cast<double>(k)) - beats[k]));
  return worst;
}

TEST(TempoFit, SteadyBeatsGiveOneTempo) {
  std::vector<double> beats;
  for (int k = 0; k < 200; ++k) beats.push_back(0.37 + k * 60.0 / 132.0);
  const TempoSettings s = tempo_from_beats(beats, 3);
  EXPECT_NEAR(s.bpm, 132.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.first_beat, 0.37);
  EXPECT_EQ(s.beats_per_bar, 3);
  EXPECT_TRUE(s.changes.empty());
  EXPECT_LT(worst_error(s, beats), 1e-9);
}

TEST(TempoFit, ATempoJumpGivesAChangeThere) {
  std::vector<double> beats;
  double t = 1.0;
  for (int k = 0; k < 64; ++k) {
    beats.push_back(t);
    t += 60.0 / (k < 32 ? 100.0 : 130.0);
  }
  const TempoSettings s = tempo_from_beats(beats);
  ASSERT_EQ(s.changes.size(), 1u);
  EXPECT_DOUBLE_EQ(s.changes[0].beat, 32.0);
  EXPECT_NEAR(s.bpm, 100.0, 1e-6);
  EXPECT_NEAR(s.changes[0].bpm, 130.0, 1e-6);
  EXPECT_LT(worst_error(s, beats), 1e-6);
}

TEST(TempoFit, ADriftingDrummerStaysWithinTheTolerance) {
  std::vector<double> beats;
  double t = 0.5, bpm = 96.0;
  for (int k = 0; k < 300; ++k) {
    beats.push_back(t + 0.002 * std::sin(k * 1.7));  // 2 ms of human jitter
    bpm += 0.05;
    t += 60.0 / bpm;
  }
  for (double tolerance : {0.005, 0.010}) {
    const TempoSettings s = tempo_from_beats(beats, 4, tolerance);
    EXPECT_LE(worst_error(s, beats), tolerance + 1e-9);
    EXPECT_GT(s.changes.size(), 0u);
    EXPECT_LT(s.changes.size(), 60u) << "a change every few beats at most";
  }
}

TEST(TempoFit, FromATrackedDrum) {
  const SynthTrack track = drum_pattern(118.0, 0.52, 15.0);
  DecodedAudio a;
  a.samples = track.samples;
  a.sample_rate = track.sample_rate;
  const BeatTracking bt = track_beats(a);
  ASSERT_TRUE(bt.result) << message_of(bt.error);
  const TempoSettings s = tempo_from_beats(bt.result->beats);
  EXPECT_TRUE(s.changes.empty());
  EXPECT_NEAR(s.bpm, 118.0, 0.05);
  const TempoMap map(s);
  for (size_t k = 0; k < track.beats.size(); ++k) EXPECT_NEAR(map.time_at(static_cast<double>(k)), track.beats[k], 0.005);
}

TEST(TempoFit, DegenerateInputGivesASingleTempo) {
  EXPECT_TRUE(tempo_from_beats(std::vector<double>{}).changes.empty());
  EXPECT_DOUBLE_EQ(tempo_from_beats(std::vector<double>{1.0}).bpm, 120.0);
  const TempoSettings backwards = tempo_from_beats(std::vector<double>{1.0, 2.0, 1.5, 3.0});
  EXPECT_TRUE(backwards.changes.empty());
  EXPECT_FALSE(check_tempo(backwards));
  const TempoSettings too_fast = tempo_from_beats(std::vector<double>{0.0, 0.01, 0.02});
  EXPECT_FALSE(check_tempo(too_fast));
}

}  // namespace
}  // namespace meihua::audio
