// The beat in the editor: snapping, tap tempo, the tempo and audio edits, and the drum
// recording loaded, summarised and played in step with the playhead.
#include "ui/editor_audio.h"
#include "ui/editor_model.h"
#include "ui/rhythm.h"
#include "ui_fixture.h"

#include "audio/synth.h"
#include "core/choreography/demo_performance.h"
#include "core/rhythm/rhythm.h"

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

// ---- the rhythm controls regenerate the routine -----------------------------------------

// The demo as the editor has it: generated keys, 120 BPM.
EditorModel demo_model() {
  EditorModel m;
  Performance doc = make_demo_performance();
  m.reset(std::move(doc), "");
  return m;
}

std::vector<double> key_times(const Performance& doc) {
  std::vector<double> out;
  for (const auto& t : doc.timeline.tracks)
    for (const Key& k : t.keys) out.push_back(k.time);
  return out;
}

TEST(RhythmEdit, HalvingTheTempoRetimesTheRoutineAsOneUndoableEdit) {
  EditorModel m = demo_model();
  ASSERT_FALSE(m.doc.routine.empty());
  const std::vector<double> before = key_times(m.doc);
  const double length = m.doc.timeline.duration();
  TempoSettings s = m.doc.tempo ? m.doc.tempo->settings() : TempoSettings{};
  const double bpm = s.bpm;
  s.bpm = bpm / 2.0;
  ASSERT_TRUE(set_tempo(m, s)) << m.status;
  // Every item keeps its beats, so the routine lasts about twice as long (jump flights stay physics).
  EXPECT_GT(m.doc.timeline.duration(), 1.6 * length);
  for (const RoutineItem& i : m.doc.routine) EXPECT_GT(i.beats, 0.0);
  const std::vector<ItemRhythm>& r = item_rhythm(m);
  ASSERT_EQ(r.size(), m.doc.routine.size());
  for (size_t i = 0; i < r.size(); ++i) EXPECT_NEAR(r[i].beats, m.doc.routine[i].beats, 1e-6) << "routine[" << i << "]";
  EXPECT_EQ(m.history.size(), 1u);
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(key_times(m.doc), before);
  EXPECT_FALSE(m.dirty());
}

TEST(RhythmEdit, ATempoOnARoutineThatDoesNotGenerateStillSetsTheMapAndSaysSo) {
  EditorModel m = demo_model();
  Performance doc = m.doc;
  doc.routine[3].left_pole = doc.routine[3].right_pole = 9999;  // no such pole
  m.reset(std::move(doc), "");
  const std::vector<double> before = key_times(m.doc);
  TempoSettings s;
  s.bpm = 90.0;
  ASSERT_TRUE(set_tempo(m, s));
  EXPECT_DOUBLE_EQ(m.doc.tempo->settings().bpm, 90.0);
  EXPECT_EQ(key_times(m.doc), before);
  EXPECT_NE(m.status.find("not retimed"), std::string::npos) << m.status;
}

TEST(RhythmEdit, ExaggerationRegeneratesLiveReportsClampsAndRefusesOutOfRange) {
  EditorModel m = demo_model();
  const std::vector<double> before = key_times(m.doc);
  const Performance original = m.doc;
  const uint64_t merge = next_merge_id();
  for (float x : {1.2f, 1.6f, 2.0f}) ASSERT_TRUE(set_exaggeration(m, x, merge)) << m.status;
  EXPECT_EQ(m.history.size(), 1u);  // a drag: one entry
  EXPECT_FLOAT_EQ(m.doc.exaggerate, 2.0f);
  // The pelvis travels further: some key moved.
  bool moved = false;
  const auto& a = original.timeline.track(TrackId::pelvis).keys;
  const auto& b = m.doc.timeline.track(TrackId::pelvis).keys;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) moved |= glm::length(a[k].position - b[k].position) > 1e-3f;
  EXPECT_TRUE(moved);
  // The factors used, and any clamp named on its item and in the status.
  const std::vector<ItemRhythm>& r = item_rhythm(m);
  ASSERT_EQ(r.size(), m.doc.routine.size());
  bool any_clamp = false;
  for (const ItemRhythm& i : r) {
    EXPECT_LE(i.exaggerate, 2.0f);
    any_clamp |= !i.clamp.empty();
  }
  EXPECT_EQ(any_clamp, m.status.find("clamped") != std::string::npos) << m.status;
  EXPECT_FALSE(set_exaggeration(m, 2.5f));
  EXPECT_FALSE(set_exaggeration(m, std::nanf("")));
  EXPECT_FLOAT_EQ(m.doc.exaggerate, 2.0f);
  ASSERT_TRUE(undo(m));
  EXPECT_FLOAT_EQ(m.doc.exaggerate, 1.0f);
  EXPECT_EQ(key_times(m.doc), before);
}

TEST(RhythmEdit, TimingOfEveryItemIsOneEdit) {
  EditorModel m = demo_model();
  ItemTiming t;
  t.swing = 0.25;
  t.hold = 0.5;
  t.anticipation = t.action = t.reaction = 1.0;
  ASSERT_TRUE(set_timing_of_all(m, t)) << m.status;
  for (const RoutineItem& i : m.doc.routine) EXPECT_EQ(i.timing, t);
  EXPECT_EQ(m.history.size(), 1u);
  t.swing = 0.9;  // beyond half a beat
  EXPECT_FALSE(set_timing_of_all(m, t));
  t.swing = 0.0;
  t.hold = -1.0;
  EXPECT_FALSE(set_timing_of_all(m, t));
  EXPECT_EQ(m.history.size(), 1u);
  ASSERT_TRUE(undo(m));
  for (const RoutineItem& i : m.doc.routine) EXPECT_TRUE(i.timing.is_default());
}

TEST(RhythmEdit, FitToTheDrumPutsEveryContactOnABeat) {
  EditorModel m = demo_model();
  // A drum at 100 BPM that starts at 0.31 s and drifts a little late.
  std::vector<double> beats;
  for (int k = 0; k < 200; ++k) beats.push_back(0.31 + k * 0.6 + k * k * 1e-5);
  ASSERT_TRUE(fit_to_drum(m, beats)) << m.status;
  EXPECT_NE(m.status.find("fitted"), std::string::npos) << m.status;
  Performance p = m.doc;
  ASSERT_FALSE(generate_timeline(p));
  EXPECT_LT(worst_contact_offset(p, beats), 0.5 / m.doc.fps);
  ASSERT_TRUE(m.doc.tempo);
  EXPECT_NEAR(m.doc.tempo->settings().bpm, 100.0, 1.0);
  EXPECT_EQ(m.history.size(), 1u);
  EXPECT_FALSE(fit_to_drum(m, {1.0}));  // not a drum
  EXPECT_FALSE(fit_to_drum(m, {1.0, 0.5, 2.0}));  // not in order
  ASSERT_TRUE(undo(m));
  EXPECT_FALSE(m.dirty());
}

TEST(RhythmEdit, LandOnTheBeatPicksAV0WhoseLandingIsABeat) {
  EditorModel m = demo_model();
  size_t jump = m.doc.routine.size();
  for (size_t i = 0; i < m.doc.routine.size() && jump == m.doc.routine.size(); ++i) {
    if (m.doc.routine[i].kind == RoutineItem::Kind::jump) jump = i;
  }
  ASSERT_LT(jump, m.doc.routine.size());
  ASSERT_TRUE(land_on_beat(m, jump, 8.0f)) << m.status;
  Performance p = m.doc;
  ASSERT_FALSE(generate_timeline(p));
  const TempoMap tempo = performance_tempo(p);
  const double landing_beat = tempo.beat_at(p.reports[jump].accent);
  EXPECT_NEAR(landing_beat, std::round(landing_beat), 1e-3) << m.status;
  EXPECT_EQ(m.history.size(), 1u);
  // Not a jump; a V0 limit that cannot make the jump.
  size_t step = jump == 0 ? 1 : 0;
  EXPECT_FALSE(land_on_beat(m, step));
  EXPECT_FALSE(land_on_beat(m, jump, 0.1f));
  EXPECT_EQ(m.history.size(), 1u);
}

// A hand edit (a pelvis key lowered 2 cm) stays on its key through the rhythm controls.
TEST(RhythmEdit, HandEditsSurviveExaggerationTheDrumFitAndLandingOnTheBeat) {
  Performance doc = make_demo_performance();
  doc.timeline.track(TrackId::pelvis).keys[12].position.y -= 0.02f;
  EditorModel m;
  m.reset(std::move(doc), "");
  auto lowered = [&] {
    for (const KeyEdit& e : m.doc.edits) {
      if (e.track == TrackId::pelvis && std::abs(e.offset.y + 0.02f) < 1e-4f) return true;
    }
    return false;
  };
  ASSERT_TRUE(set_exaggeration(m, 1.3f)) << m.status;
  EXPECT_TRUE(lowered()) << "after the exaggeration";
  std::vector<double> beats;
  for (int k = 0; k < 200; ++k) beats.push_back(0.2 + k * 0.55);
  ASSERT_TRUE(fit_to_drum(m, beats)) << m.status;
  EXPECT_TRUE(lowered()) << "after the fit";
  size_t jump = 0;
  while (jump < m.doc.routine.size() && m.doc.routine[jump].kind != RoutineItem::Kind::jump) ++jump;
  ASSERT_LT(jump, m.doc.routine.size());
  ASSERT_TRUE(land_on_beat(m, jump, 8.0f)) << m.status;
  EXPECT_TRUE(lowered()) << "after landing on the beat";
}

// A drum shorter than the routine: the contacts after its last beat fall on its tempo,
// continued, and the status says so.
TEST(RhythmEdit, ADrumShorterThanTheRoutineGoesOnAtItsLastTempo) {
  EditorModel m = demo_model();
  ASSERT_GT(m.doc.timeline.duration(), 12.0);
  std::vector<double> beats;
  for (int k = 0; k < 16; ++k) beats.push_back(0.5 + k * 0.6);  // 100 BPM, 9.5 s
  ASSERT_TRUE(fit_to_drum(m, beats)) << m.status;
  EXPECT_NE(m.status.find("outlasts the recording"), std::string::npos) << m.status;
  std::vector<double> continued = beats;
  while (continued.back() < 3.0 * m.doc.timeline.duration()) continued.push_back(continued.back() + 0.6);
  Performance p = m.doc;
  ASSERT_FALSE(generate_timeline(p));
  EXPECT_LT(worst_contact_offset(p, continued), 0.5 / m.doc.fps);
}

}  // namespace
}  // namespace meihua::ui
