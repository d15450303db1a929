// The beat tracker on a test set of drum tracks with known beats (src/audio/synth.h,
// drum_track): the lion-dance drum (accents on 1 and 3, soft 2 and 4, rolls, crash and
// Chinese cymbals) at 110 and 140 BPM, a ramp from 100 to 130 BPM over 40 s, a live
// drummer (12 ms jitter, a slow +-3 % drift), 2 s of silence then a quiet intro, a tonal
// pad under the drums, and steady rock at 84 to 160 BPM. Checked against the TRUE
// beats: the tempo within 4 %, at least 95 % of the beats with a detected beat within
// 70 ms and 90 % within 15 ms.
#include "audio/beats.h"
#include "audio/synth.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ostream>
#include <string>
#include <vector>

namespace meihua::audio {
namespace {

struct Case {
  std::string name;
  DrumOptions opts;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

DrumOptions drum_options(DrumStyle style, std::vector<double> beats, double seconds) {
  DrumOptions s;
  s.style = style;
  s.beats = std::move(beats);
  s.seconds = seconds;
  return s;
}

std::vector<Case> test_set() {
  std::vector<Case> out;
  out.push_back({"lion_dance_110", drum_options(DrumStyle::lion_dance, steady_beats(110.0, 0.53, 30.0), 30.0)});
  out.push_back({"lion_dance_140", drum_options(DrumStyle::lion_dance, steady_beats(140.0, 0.31, 30.0), 30.0)});
  out.push_back({"ramp_100_130", drum_options(DrumStyle::lion_dance, ramp_beats(100.0, 130.0, 0.4, 0.4, 40.4, 42.0), 42.0)});
  {
    DrumOptions s = drum_options(DrumStyle::lion_dance, drifting_beats(118.0, 0.03, 24.0, 0.45, 48.0), 48.0);
    s.jitter_ms = 12.0;
    s.seed = 7;
    out.push_back({"live_drummer", s});
  }
  {
    DrumOptions s = drum_options(DrumStyle::lion_dance, steady_beats(104.0, 0.2, 30.0), 30.0);
    s.silence = 2.0;
    s.intro_until = 10.0;
    s.intro_gain = 0.06;
    out.push_back({"quiet_intro", s});
  }
  {
    DrumOptions s = drum_options(DrumStyle::lion_dance, steady_beats(112.0, 0.6, 30.0), 30.0);
    s.pad = true;
    out.push_back({"lion_dance_pad", s});
  }
  {
    DrumOptions s = drum_options(DrumStyle::rock, steady_beats(120.0, 0.35, 30.0), 30.0);
    s.pad = true;
    out.push_back({"rock_pad_120", s});
  }
  for (double bpm : {84.0, 100.0, 128.0, 160.0}) {
    out.push_back({"rock_" + std::to_string(static_cast<int>(bpm)), drum_options(DrumStyle::rock, steady_beats(bpm, 0.27, 30.0), 30.0)});
  }
  return out;
}

struct Score {
  double true_bpm = 0.0, bpm = 0.0, confidence = 0.0;
  double within15 = 0.0, within70 = 0.0;  // shares of the true beats
  size_t detected = 0, truth = 0;
};

// The share of true beats with a detected beat within `tolerance` seconds.
double share_within(const std::vector<double>& truth, const std::vector<double>& detected, double tolerance) {
  size_t found = 0;
  for (double t : truth) {
    const auto it = std::lower_bound(detected.begin(), detected.end(), t - tolerance);
    if (it != detected.end() && *it <= t + tolerance) ++found;
  }
  return truth.empty() ? 0.0 : static_cast<double>(found) / static_cast<double>(truth.size());
}

class DrumSet : public ::testing::TestWithParam<Case> {};

TEST_P(DrumSet, TempoAndBeatsMatchTheTrueBeats) {
  const Case& c = GetParam();
  const SynthTrack track = drum_track(c.opts);
  ASSERT_GE(track.beats.size(), 20u);
  const BeatTracking bt = track_beats(as_decoded_audio(track));
  ASSERT_TRUE(bt.result) << message_of(bt.error);
  const BeatResult& r = *bt.result;
  Score s;
  s.true_bpm = 60.0 * static_cast<double>(track.beats.size() - 1) / (track.beats.back() - track.beats.front());
  s.bpm = r.bpm;
  s.confidence = r.confidence;
  s.within15 = share_within(track.beats, r.beats, 0.015);
  s.within70 = share_within(track.beats, r.beats, 0.070);
  std::printf("%-16s true %6.2f BPM  found %6.2f BPM  confidence %.3f (half %.2f, double %.2f)  within 15 ms %5.1f %%  within 70 ms %5.1f %%  %zu/%zu beats\n",
              c.name.c_str(), s.true_bpm, s.bpm, s.confidence, r.half_tempo_strength, r.double_tempo_strength,
              100.0 * s.within15, 100.0 * s.within70, r.beats.size(), track.beats.size());
  if (std::getenv("MEIHUA_PRINT_BEATS")) {
    for (size_t i = 0; i < std::min<size_t>(std::getenv("MEIHUA_PRINT_BEATS")[0] == 0 ? 12 : 200, r.beats.size()); ++i) std::printf("  %.4f", r.beats[i]);
    std::printf("\n");
    for (size_t i = 0; i < std::min<size_t>(std::getenv("MEIHUA_PRINT_BEATS")[0] == 0 ? 12 : 200, track.beats.size()); ++i) std::printf("  %.4f", track.beats[i]);
    std::printf("\n");
  }
  EXPECT_NEAR(s.bpm / s.true_bpm, 1.0, 0.04) << "tempo";
  EXPECT_GE(s.within70, 0.95);
  EXPECT_GE(s.within15, 0.90);
  // Not more beats than the drum has (a doubled tempo would find every true beat too).
  EXPECT_LE(r.beats.size(), track.beats.size() + 2);
}

// aubio's own tracker on the same track: printed for comparison, and meihua must place
// at least as many true beats within 15 ms.
TEST_P(DrumSet, AtLeastAsGoodAsAubiosTracker) {
  const Case& c = GetParam();
  const SynthTrack track = drum_track(c.opts);
  const BeatTracking ours = track_beats(as_decoded_audio(track));
  const BeatTracking theirs = track_beats_aubio(as_decoded_audio(track));
  ASSERT_TRUE(ours.result);
  ASSERT_TRUE(theirs.result) << message_of(theirs.error);
  const double o15 = share_within(track.beats, ours.result->beats, 0.015);
  const double a15 = share_within(track.beats, theirs.result->beats, 0.015);
  const double a70 = share_within(track.beats, theirs.result->beats, 0.070);
  std::printf("%-16s aubio: %6.2f BPM  within 15 ms %5.1f %%  within 70 ms %5.1f %%  %zu beats; meihua within 15 ms %5.1f %%\n",
              c.name.c_str(), theirs.result->bpm, 100.0 * a15, 100.0 * a70, theirs.result->beats.size(), 100.0 * o15);
  EXPECT_GE(o15, a15);
}

INSTANTIATE_TEST_SUITE_P(Tracks, DrumSet, ::testing::ValuesIn(test_set()),
                         [](const auto& p) { return p.param.name; });

}  // namespace
}  // namespace meihua::audio

namespace meihua::audio {
namespace {

// The confidence is low when half or double the tempo is nearly as strong (isochronous
// clicks at 160 BPM: 80 is as good a reading), high on the lion-dance drum whose
// half-tempo pulse (the accents on 1 and 3) is weaker than its beat.
TEST(DrumSetConfidence, LowWhenHalfOrDoubleIsNearlyAsStrong) {
  const BeatTracking clicks = track_beats(as_decoded_audio(click_track(160.0, 0.2, 20.0)));
  ASSERT_TRUE(clicks.result);
  EXPECT_GT(std::max(clicks.result->half_tempo_strength, clicks.result->double_tempo_strength), 0.85);
  EXPECT_LT(clicks.result->confidence, 0.5);
  const BeatTracking lion = track_beats(as_decoded_audio(drum_track(drum_options(DrumStyle::lion_dance, steady_beats(110.0, 0.53, 30.0), 30.0))));
  ASSERT_TRUE(lion.result);
  EXPECT_LT(lion.result->half_tempo_strength, 0.7);
  EXPECT_GT(lion.result->confidence, 0.8);
}

}  // namespace
}  // namespace meihua::audio
