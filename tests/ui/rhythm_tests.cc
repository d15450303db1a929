// The beat in the editor: snapping, tap tempo, the tempo and audio edits, and the drum
// recording loaded, summarised and played in step with the playhead.
#include "ui/editor_audio.h"
#include "ui/editor_model.h"
#include "ui/rhythm.h"
#include "ui_fixture.h"

#include "audio/synth.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <thread>

namespace meihua::ui {
namespace {

EditorModel model_with_tempo(double bpm, double first_beat) {
  EditorModel m;
  Performance doc = test::make_test_performance();
  TempoSettings s;
  s.bpm = bpm;
  s.first_beat = first_beat;
  doc.tempo = TempoMap(s);
  m.reset(std::move(doc), "");
  return m;
}

TEST(BeatSnap, SnapsToBeatsAndSubBeatsOnlyWithATempoMap) {
  EditorModel m = model_with_tempo(120.0, 0.1);  // beats at 0.1, 0.6, 1.1, ...
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.8, BeatSnap::beat), 0.6);
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.9, BeatSnap::beat), 1.1);
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.8, BeatSnap::half), 0.85);
  EXPECT_NEAR(snap_to_beat(m.doc, 0.8, BeatSnap::third), 0.6 + 0.5 / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.8, BeatSnap::quarter), 0.85);
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.8, BeatSnap::off), 0.8);
  EXPECT_TRUE(std::isnan(snap_to_beat(m.doc, std::nan(""), BeatSnap::beat)));
  m.doc.tempo.reset();
  EXPECT_DOUBLE_EQ(snap_to_beat(m.doc, 0.8, BeatSnap::beat), 0.8);
  EXPECT_STREQ(beat_snap_name(BeatSnap::third), "1/3");
  EXPECT_EQ(beat_snap_division(BeatSnap::quarter), 4);
}

TEST(TapTempo, TempoFromTheClockAndTheFirstBeatFromThePlayhead) {
  TapTempo tap;
  EXPECT_FALSE(tap.bpm());
  // Taps 0.5 s apart (120 BPM) with a little jitter, while the playhead ran from 3.30 s.
  const double jitter[] = {0.004, -0.003, 0.002, -0.004, 0.003, 0.0};
  for (int i = 0; i < 6; ++i) tap.tap(100.0 + 0.5 * i + jitter[i], 3.3 + 0.5 * i + jitter[i]);
  ASSERT_TRUE(tap.bpm());
  EXPECT_NEAR(*tap.bpm(), 120.0, 0.5);
  TempoSettings base;
  base.beats_per_bar = 4;
  const auto s = tap.apply(base);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->bpm, 120.0, 0.5);
  // The first tap (3.30 s) is a bar line; bars are 2 s, so the map starts at 3.3 - 2 * 2 =
  // -0.7 s (the earliest bar line after -1 bar), keeping a bar line on the first tap.
  EXPECT_NEAR(s->first_beat, -0.7, 0.02);
  const TempoMap map(*s);
  EXPECT_NEAR(map.beat_at(3.3), std::round(map.beat_at(3.3)), 0.05);
  EXPECT_EQ(map.bar_beat(map.snap_beat(3.3)).beat, 1);
}

TEST(TapTempo, PausedTapsSetOnlyTheTempoAndAPauseStartsAgain) {
  TapTempo tap;
  for (int i = 0; i < 4; ++i) tap.tap(10.0 + 0.75 * i, std::nullopt);  // 80 BPM
  TempoSettings base;
  base.first_beat = 0.25;
  const auto s = tap.apply(base);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->bpm, 80.0, 1e-9);
  EXPECT_DOUBLE_EQ(s->first_beat, 0.25);
  tap.tap(10.0 + 0.75 * 3 + 5.0, std::nullopt);  // a long pause: a new count
  EXPECT_EQ(tap.count(), 1u);
  EXPECT_FALSE(tap.bpm());
  // Three times the interval also restarts it, before kResetSeconds.
  TapTempo fast;
  for (int i = 0; i < 3; ++i) fast.tap(0.3 * i, std::nullopt);
  fast.tap(0.6 + 1.0, std::nullopt);
  EXPECT_EQ(fast.count(), 1u);
}

TEST(TapTempo, RefusesTempiOutsideTheMapsRangeAndBadClocks) {
  TapTempo slow;
  slow.tap(0.0, std::nullopt);
  slow.tap(2.4, std::nullopt);  // 25 BPM: allowed
  EXPECT_TRUE(slow.bpm());
  TapTempo fast;
  for (int i = 0; i < 4; ++i) fast.tap(0.1 * i, std::nullopt);  // 600 BPM
  EXPECT_FALSE(fast.bpm());
  EXPECT_FALSE(fast.apply(TempoSettings{}));
  TapTempo odd;
  odd.tap(std::nan(""), std::nullopt);
  EXPECT_EQ(odd.count(), 0u);
  odd.tap(1.0, std::nullopt);
  odd.tap(0.5, std::nullopt);  // backwards: starts again
  EXPECT_EQ(odd.count(), 1u);
}

TEST(TempoEdit, SetChangeAndRemoveAreUndoable) {
  EditorModel m;
  m.reset(test::make_test_performance(), "");
  TempoSettings s;
  s.bpm = 96.0;
  ASSERT_TRUE(set_tempo(m, s));
  ASSERT_TRUE(m.doc.tempo);
  EXPECT_DOUBLE_EQ(m.doc.tempo->settings().bpm, 96.0);
  EXPECT_TRUE(m.dirty());
  EXPECT_EQ(m.history.undo_label(), "add tempo map");
  // A drag folds into one entry.
  const uint64_t merge = next_merge_id();
  for (double bpm : {97.0, 98.0, 99.0}) {
    s.bpm = bpm;
    ASSERT_TRUE(set_tempo(m, s, merge));
  }
  EXPECT_EQ(m.history.size(), 2u);
  ASSERT_TRUE(undo(m));
  EXPECT_DOUBLE_EQ(m.doc.tempo->settings().bpm, 96.0);
  ASSERT_TRUE(undo(m));
  EXPECT_FALSE(m.doc.tempo);
  EXPECT_FALSE(m.dirty());
  ASSERT_TRUE(redo(m));
  ASSERT_TRUE(set_tempo(m, std::nullopt));
  EXPECT_FALSE(m.doc.tempo);
  // Nothing changes, nothing recorded.
  const size_t entries = m.history.size();
  EXPECT_TRUE(set_tempo(m, std::nullopt));
  EXPECT_EQ(m.history.size(), entries);
}

TEST(TempoEdit, RefusesWhatTheFileCouldNotHold) {
  EditorModel m;
  m.reset(test::make_test_performance(), "");
  TempoSettings s;
  s.bpm = 1000.0;
  const Result r = set_tempo(m, s);
  EXPECT_FALSE(r);
  EXPECT_NE(r.error.find("bpm"), std::string::npos) << r.error;
  EXPECT_FALSE(m.doc.tempo);
  EXPECT_EQ(m.history.size(), 0u);
}

TEST(AudioEdit, WritesThePathRelativeToTheFilesFolderAndRefusesControlCharacters) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "meihua_rhythm_audio_edit";
  std::filesystem::create_directories(dir / "drums");
  EditorModel m;
  m.reset(test::make_test_performance(), (dir / "dance.json").string());
  ASSERT_TRUE(set_audio_path(m, (dir / "drums" / "take1.wav").string()));
  EXPECT_EQ(m.doc.audio, "drums/take1.wav");
  ASSERT_TRUE(set_audio_path(m, "/elsewhere/take2.flac"));
  EXPECT_EQ(m.doc.audio, "/elsewhere/take2.flac");
  EXPECT_FALSE(set_audio_path(m, "bad\npath.wav"));
  EXPECT_EQ(m.doc.audio, "/elsewhere/take2.flac");
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.audio, "drums/take1.wav");
  ASSERT_TRUE(set_audio_path(m, ""));
  EXPECT_EQ(m.doc.audio, "");
  std::filesystem::remove_all(dir);
}

// A drum track written to disk and named by the document.
struct DrumFixture : ::testing::Test {
  // One folder per test: ctest runs these in parallel processes.
  std::filesystem::path dir = std::filesystem::temp_directory_path() /
                              (std::string("meihua_rhythm_drum_") +
                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  EditorModel m;
  void SetUp() override {
    std::filesystem::create_directories(dir);
    const audio::SynthTrack t = audio::drum_pattern(100.0, 0.25, 12.0);
    ASSERT_FALSE(audio::write_audio_file((dir / "drum.wav").string(), t.samples, t.sample_rate, audio::AudioFileFormat::wav_pcm16));
    Performance doc = test::make_test_performance();
    doc.audio = "drum.wav";
    m.reset(std::move(doc), (dir / "dance.json").string());
  }
  void TearDown() override { std::filesystem::remove_all(dir); }
};

TEST_F(DrumFixture, LoadsTheNamedAudioAndOffersItsBeats) {
  EditorAudio a;
  EXPECT_TRUE(a.sync(m, false));
  ASSERT_TRUE(a.loaded()) << a.error;
  EXPECT_NEAR(a.decoded->duration(), 12.0, 0.01);
  ASSERT_TRUE(a.beats) << a.beats_error;
  EXPECT_NEAR(a.beats->bpm, 100.0, 0.5);
  EXPECT_NEAR(a.beats->offset, 0.25, 0.02);
  EXPECT_NE(m.status.find("100."), std::string::npos) << m.status;  // offered in the status bar
  EXPECT_FALSE(a.sync(m, false));                                   // nothing changed: no reload
  // The waveform summary shows the hits: louder buckets on the beats.
  const auto w = a.waveform.summary(0.0, 12.0, 240);
  ASSERT_EQ(w.size(), 240u);
  float loud = 0.0f;
  for (const auto& b : w) loud = std::max(loud, b.max);
  EXPECT_GT(loud, 0.3f);
}

TEST_F(DrumFixture, AMissingFileIsAnErrorAndTheDocumentStaysUsable) {
  ASSERT_TRUE(set_audio_path(m, "no_such_drum.wav"));
  EditorAudio a;
  EXPECT_TRUE(a.sync(m, false));
  EXPECT_FALSE(a.loaded());
  EXPECT_NE(a.error.find("no_such_drum.wav"), std::string::npos) << a.error;
  EXPECT_NE(m.status.find("audio:"), std::string::npos) << m.status;
  EXPECT_EQ(m.doc.timeline.track(TrackId::pelvis).keys.size(), 6u);
  a.follow(m, 0.0);  // no playback: nothing to do, no crash
  ASSERT_TRUE(undo(m));  // back to drum.wav: loads
  EXPECT_TRUE(a.sync(m, false));
  EXPECT_TRUE(a.loaded());
}

TEST_F(DrumFixture, PlaybackFollowsTheAudioClockAndStopsWithThePlayhead) {
  ::setenv("SDL_AUDIODRIVER", "no_such_driver", 1);  // no device: the silent clock
  EditorAudio a;
  a.sync(m, true);
  ::unsetenv("SDL_AUDIODRIVER");
  ASSERT_TRUE(a.playback);
  EXPECT_FALSE(a.playback->audible());
  EXPECT_NE(m.status.find("silent"), std::string::npos) << m.status;  // said once
  m.view.playhead = 1.0;
  m.view.playing = true;
  a.follow(m, 0.0);
  EXPECT_TRUE(a.playback->playing());
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  a.follow(m, 0.06);
  EXPECT_GT(m.view.playhead, 1.0);  // the audio clock moved it
  EXPECT_LT(m.view.playhead, 4.0);  // and not past the sleep (loosely: a loaded machine sleeps long)
  // A jump of the playhead (a loop, a click on the ruler) seeks the audio.
  m.view.playhead = 0.2;
  a.follow(m, 0.07);
  EXPECT_NEAR(a.playback->position(), 0.2, 0.05);
  // Not at 1x: silent, said once.
  m.view.speed = 0.5;
  m.status.clear();
  a.follow(m, 0.08);
  EXPECT_FALSE(a.playback->playing());
  EXPECT_NE(m.status.find("1x"), std::string::npos) << m.status;
  m.view.speed = 1.0;
  // Paused: a scrub plays a snippet, which stops by itself.
  m.view.playing = false;
  a.follow(m, 0.1);
  m.view.playhead = 2.0;
  a.follow(m, 0.2);
  EXPECT_TRUE(a.playback->playing());
  a.follow(m, 0.2 + EditorAudio::kSnippetSeconds + 0.01);
  EXPECT_FALSE(a.playback->playing());
}

}  // namespace
}  // namespace meihua::ui
