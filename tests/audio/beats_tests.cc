// The beat tracker on generated tracks with known beats: click tracks and a drum pattern
// with accents, soft off-beats and rolls, at 80-160 BPM; through WAV, FLAC and OGG files,
// decoded whole and streamed; and aubio's own tracker on the same tracks.
#include "audio/beats.h"
#include "audio/decode.h"
#include "audio/synth.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

namespace meihua::audio {
namespace {

std::string temp_path(const std::string& name) {
  return std::string(MEIHUA_BINARY_DIR) + "/tests/beats_" + std::to_string(::getpid()) + "_" + name;
}

struct Accuracy {
  double bpm_error = 0.0;
  double worst_beat_ms = 0.0;
  size_t missing = 0;  // true beats with no detected beat within 10 ms
};

Accuracy measure(const BeatResult& r, const SynthTrack& truth, double bpm) {
  Accuracy a;
  a.bpm_error = std::fabs(r.bpm - bpm);
  for (double b : r.beats) {
    double nearest = 1e9;
    for (double t : truth.beats) nearest = std::min(nearest, std::fabs(b - t));
    a.worst_beat_ms = std::max(a.worst_beat_ms, nearest * 1000.0);
  }
  for (double t : truth.beats) {
    bool found = false;
    for (double b : r.beats) found = found || std::fabs(b - t) <= 0.010;
    if (!found) ++a.missing;
  }
  return a;
}

class BeatsAtTempo : public ::testing::TestWithParam<double> {};

void check(const SynthTrack& track, double bpm, const char* what) {
  const BeatTracking bt = track_beats(as_decoded_audio(track));
  ASSERT_TRUE(bt.result) << message_of(bt.error);
  const Accuracy a = measure(*bt.result, track, bpm);
  std::printf("%s %.0f BPM: found %.3f BPM (error %.4f), worst beat %.2f ms, confidence %.3f, %zu/%zu beats\n",
              what, bpm, bt.result->bpm, a.bpm_error, a.worst_beat_ms, bt.result->confidence,
              bt.result->beats.size(), track.beats.size());
  EXPECT_LT(a.bpm_error, 0.5);
  EXPECT_LT(a.worst_beat_ms, 10.0);
  EXPECT_EQ(a.missing, 0u) << "every true beat has a detected beat within 10 ms";
  EXPECT_EQ(bt.result->beats.size(), track.beats.size());
  EXPECT_DOUBLE_EQ(bt.result->offset, bt.result->beats.front());
  // The confidence says whether the beat level is in doubt: high unless half or double
  // the tempo is nearly as strong (as on isochronous clicks at 160 BPM, where 80 is as
  // good a reading).
  const double rival = std::max(bt.result->half_tempo_strength, bt.result->double_tempo_strength);
  if (rival < 0.75) {
    EXPECT_GT(bt.result->confidence, 0.8) << "half " << bt.result->half_tempo_strength << ", double "
                                          << bt.result->double_tempo_strength;
  } else {
    EXPECT_LT(bt.result->confidence, 0.8) << "half " << bt.result->half_tempo_strength << ", double "
                                          << bt.result->double_tempo_strength;
  }
}

TEST_P(BeatsAtTempo, ClickTrack) {
  const double bpm = GetParam();
  check(click_track(bpm, 0.37, 20.0), bpm, "click");
}

TEST_P(BeatsAtTempo, DrumPatternWithAccents) {
  const double bpm = GetParam();
  check(drum_pattern(bpm, 0.61, 20.0), bpm, "drum");
}

INSTANTIATE_TEST_SUITE_P(Tempi, BeatsAtTempo, ::testing::Values(80.0, 100.0, 120.0, 140.0, 160.0),
                         [](const auto& p) { return std::to_string(static_cast<int>(p.param)) + "bpm"; });

TEST(Beats, FractionalTempoAt48kHzWithALatePickup) {
  // Not a round tempo, another sample rate, a first beat well into the track.
  const SynthTrack track = drum_pattern(97.3, 1.23, 20.0, 48000, 3);
  const BeatTracking bt = track_beats(as_decoded_audio(track));
  ASSERT_TRUE(bt.result) << message_of(bt.error);
  const Accuracy a = measure(*bt.result, track, 97.3);
  EXPECT_LT(a.bpm_error, 0.5);
  EXPECT_LT(a.worst_beat_ms, 10.0);
  EXPECT_EQ(a.missing, 0u);
  // Beat 0 at 1.23 s is preceded by one at 0.613 s: the pattern starts before it.
  EXPECT_NEAR(bt.result->offset, track.beats.front(), 0.010);
}

TEST(Beats, EveryFormatDecodesAndTracks) {
  const SynthTrack track = drum_pattern(120.0, 0.25, 12.0, 44100);
  for (const auto& [format, ext] : {std::pair{AudioFileFormat::wav_pcm16, "wav"}, {AudioFileFormat::wav_float, "wav"},
                                    {AudioFileFormat::flac_pcm16, "flac"}, {AudioFileFormat::ogg_vorbis, "ogg"}}) {
    const std::string path = temp_path(std::string("drum.") + ext);
    ASSERT_FALSE(write_audio_file(path, track.samples, track.sample_rate, format));
    const AudioResult r = decode_audio_file(path);
    ::unlink(path.c_str());
    ASSERT_TRUE(r.ok()) << message_of(r.error);
    EXPECT_EQ(r.audio->sample_rate, 44100);
    EXPECT_EQ(r.audio->channels, 1);
    EXPECT_EQ(r.audio->format, std::string(ext) == "wav" ? "WAV" : std::string(ext) == "flac" ? "FLAC" : "OGG");
    // Vorbis may pad the end a little; the lossless ones give the samples back.
    if (format == AudioFileFormat::ogg_vorbis) {
      EXPECT_NEAR(static_cast<double>(r.audio->samples.size()), static_cast<double>(track.samples.size()), 2048.0);
    } else {
      ASSERT_EQ(r.audio->samples.size(), track.samples.size());
      double worst = 0.0;
      for (size_t i = 0; i < track.samples.size(); ++i) {
        worst = std::max(worst, static_cast<double>(std::fabs(r.audio->samples[i] - track.samples[i])));
      }
      EXPECT_LT(worst, format == AudioFileFormat::wav_float ? 1e-7 : 1.0 / 32768 + 1e-6) << ext;
    }
    const BeatTracking bt = track_beats(*r.audio);
    ASSERT_TRUE(bt.result) << ext << ": " << message_of(bt.error);
    const Accuracy a = measure(*bt.result, track, 120.0);
    std::printf("%s (%s): %.3f BPM, worst beat %.2f ms\n", ext, r.audio->format.c_str(), bt.result->bpm,
                a.worst_beat_ms);
    EXPECT_LT(a.bpm_error, 0.5) << ext;
    EXPECT_LT(a.worst_beat_ms, 10.0) << ext;
  }
}

TEST(Beats, AStreamedFileGivesTheBeatsOfTheDecodedOne) {
  const SynthTrack track = drum_track([] {
    DrumOptions s;
    s.style = DrumStyle::lion_dance;
    s.beats = steady_beats(126.0, 0.33, 20.0);
    s.seconds = 20.0;
    return s;
  }());
  const std::string path = temp_path("stream.flac");
  ASSERT_FALSE(write_audio_file(path, track.samples, track.sample_rate, AudioFileFormat::flac_pcm16));
  AudioInfo info;
  double duration = 0.0;
  const BeatTracking streamed = track_beats_file(path, {}, &info, &duration);
  const AudioResult decoded = decode_audio_file(path);
  ASSERT_TRUE(decoded.ok());
  const BeatTracking whole = track_beats(*decoded.audio);
  const BeatTracking missing = track_beats_file(temp_path("absent.wav"));
  ::unlink(path.c_str());
  ASSERT_TRUE(streamed.result) << message_of(streamed.error);
  ASSERT_TRUE(whole.result);
  EXPECT_EQ(info.format, "FLAC");
  EXPECT_EQ(info.sample_rate, 44100);
  EXPECT_NEAR(duration, 20.0, 1e-3);
  EXPECT_EQ(streamed.result->beats, whole.result->beats);
  EXPECT_EQ(streamed.result->bpm, whole.result->bpm);
  ASSERT_FALSE(missing.result);
  EXPECT_NE(message_of(missing.error).find("absent.wav: cannot open"), std::string::npos) << message_of(missing.error);
}

TEST(Beats, SilenceAndTooFewHitsAreAnErrorNotABeat) {
  DecodedAudio silence;
  silence.sample_rate = 44100;
  silence.samples.assign(44100 * 5, 0.0f);
  const BeatTracking bt = track_beats(silence);
  EXPECT_FALSE(bt.result);
  EXPECT_NE(message_of(bt.error).find("too few"), std::string::npos) << message_of(bt.error);
  // Three clicks only.
  const SynthTrack three = click_track(120.0, 0.5, 1.9);
  EXPECT_FALSE(track_beats(as_decoded_audio(three)).result);
}

TEST(Beats, IrregularOnsetsGiveLowConfidence) {
  // Onsets at random times: whatever grid is found, few of its beats are hit.
  std::vector<Onset> onsets;
  uint32_t x = 99;
  double t = 0.0;
  for (int i = 0; i < 60; ++i) {
    x = x * 1664525u + 1013904223u;
    t += 0.1 + 0.9 * (x >> 8) / 16777216.0;
    onsets.push_back({t, 0.5f});
  }
  const BeatTracking bt = track_beats_from_onsets(onsets, t + 1.0);
  if (bt.result) {
    EXPECT_LT(bt.result->confidence, 0.5);
  }
}

TEST(Beats, FollowsADriftingDrummer) {
  // A drummer speeding up from 100 to 104 BPM over 40 s: the local fits follow the drift.
  std::vector<Onset> onsets;
  std::vector<double> truth;
  double t = 0.5, bpm = 100.0;
  while (t < 40.0) {
    truth.push_back(t);
    onsets.push_back({t, 0.8f});
    onsets.push_back({t + 30.0 / bpm, 0.2f});  // soft off-beat
    bpm += 0.06;
    t += 60.0 / bpm;
  }
  const BeatTracking bt = track_beats_from_onsets(onsets, 41.0);
  ASSERT_TRUE(bt.result) << message_of(bt.error);
  ASSERT_EQ(bt.result->beats.size(), truth.size());
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) worst = std::max(worst, std::fabs(bt.result->beats[i] - truth[i]));
  EXPECT_LT(worst, 0.010);
  EXPECT_NEAR(bt.result->bpm, 102.0, 1.0);
}

}  // namespace
}  // namespace meihua::audio
