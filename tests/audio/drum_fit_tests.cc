// Fitting the demo routine to tracked drums of the test set (src/audio/synth.h), judged
// against the TRUE beats: every contact within half a frame of a true beat and inside
// the recording; the routine ends by the drum's last beat when it can, and says by how
// many beats it overruns when it cannot; a steady drum is one tempo, a ramp changes
// tempo only where it ramps; a quiet intro does not stretch the first step.
#include "audio/beats.h"
#include "audio/synth.h"
#include "audio/tempo_fit.h"
#include "core/choreography/demo_performance.h"
#include "core/rhythm/rhythm.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

namespace meihua::audio {
namespace {

const Skeleton& skeleton() {
  static const Skeleton sk;
  return sk;
}

DrumOptions drum_options(DrumStyle style, std::vector<double> beats, double seconds) {
  DrumOptions s;
  s.style = style;
  s.beats = std::move(beats);
  s.seconds = seconds;
  return s;
}

double nearest(const std::vector<double>& truth, double t) {
  double d = 1e300;
  for (double b : truth) d = std::min(d, std::fabs(b - t));
  return d;
}

struct Fitted {
  Performance perf;
  FitReport report;
  std::vector<double> detected;
};

Fitted fit(const SynthTrack& track) {
  Fitted f;
  const BeatTracking bt = track_beats(as_decoded_audio(track));
  EXPECT_TRUE(bt.result) << message_of(bt.error);
  if (!bt.result) return f;
  f.detected = bt.result->beats;
  f.perf = make_demo_routine();
  f.report = fit_to_beats(f.perf, skeleton(), f.detected);
  EXPECT_FALSE(f.report.error) << message_of(f.report.error);
  return f;
}

// Every contact within half a frame of a true beat and not after the drum's last beat.
void expect_on_true_beats(const Fitted& f, const SynthTrack& track, const char* what) {
  size_t contacts = 0;
  double worst = 0.0;
  for (const ItemReport& r : f.perf.reports) {
    for (double c : r.contacts) {
      ++contacts;
      worst = std::max(worst, nearest(track.beats, c));
      EXPECT_LE(c, track.beats.back() + 1e-3) << what << ": a contact at " << c << " s is after the drum's last beat";
    }
  }
  std::printf("%-14s %zu contacts, worst %.2f ms from a true beat (half a frame: %.2f ms), routine %.2f s, drum's last beat %.2f s, %zu tempo changes, overrun %g beats\n",
              what, contacts, worst * 1e3, 0.5e3 / f.perf.fps, f.perf.timeline.duration(), track.beats.back(),
              f.report.tempo_changes, f.report.overrun_beats);
  EXPECT_GT(contacts, 10u);
  EXPECT_LE(worst, 0.5 / f.perf.fps) << what;
  EXPECT_EQ(f.report.overrun_beats, 0.0) << what;
  EXPECT_EQ(f.report.contacts_after, 0u) << what;
  EXPECT_LE(f.perf.timeline.duration(), track.beats.back() + 1e-3) << what << ": the routine ends after the drum";
  EXPECT_LE(f.report.worst, 0.5 / f.perf.fps);
}

TEST(DrumFit, LionDanceSteadyIsOneTempoAndTheRoutineEndsWithTheDrum) {
  // The demo routine at its designed lengths takes about 103 beats at 140 BPM (44 s):
  // on this 32 s drum its items have to give beats.
  const SynthTrack track = drum_track(drum_options(DrumStyle::lion_dance, steady_beats(140.0, 0.53, 32.0), 32.0));
  const Fitted f = fit(track);
  expect_on_true_beats(f, track, "lion 140");
  EXPECT_EQ(f.report.tempo_changes, 0u) << "a steady drum is one tempo";
  EXPECT_TRUE(tempo_from_beats(f.detected).changes.empty());
}

TEST(DrumFit, ARampChangesTempoWhereItRamps) {
  // 100 BPM to 20 s, a ramp to 130 BPM at 40 s, then 130 BPM to 60 s.
  const SynthTrack track = drum_track(drum_options(DrumStyle::lion_dance, ramp_beats(100.0, 130.0, 0.4, 20.0, 40.0, 60.0), 60.0));
  const Fitted f = fit(track);
  expect_on_true_beats(f, track, "ramp");
  ASSERT_TRUE(f.perf.tempo);
  // The fitted map and the editor's map from the same beats: no change before the ramp,
  // rising changes in it, and in the steady part after it at most one change every four
  // bars (where the detected beats wander by up to 7 ms around the rolls and the crash,
  // more than the map's 5 ms tolerance).
  for (const TempoSettings& settings : {f.perf.tempo->settings(), tempo_from_beats(f.detected)}) {
    const TempoMap map(settings);
    EXPECT_NEAR(settings.bpm, 100.0, 1.0);
    double previous = settings.bpm;
    size_t in_ramp = 0, after = 0;
    for (const TempoChange& c : settings.changes) {
      const double t = map.time_at(c.beat);
      EXPECT_GT(t, 19.0) << "no tempo change before the ramp (beat " << c.beat << ")";
      if (t < 41.0) {
        EXPECT_GT(c.bpm, previous - 0.5) << "the tempo rises in the ramp";
        ++in_ramp;
      } else {
        EXPECT_NEAR(c.bpm, 130.0, 2.0);
        ++after;
      }
      previous = c.bpm;
    }
    std::printf("ramp map: %zu changes in the ramp, %zu after it\n", in_ramp, after);
    EXPECT_GT(in_ramp, 3u);
    EXPECT_LT(in_ramp, 19u) << "fewer changes than half the ramp's beats";
    EXPECT_LE(after, 5u) << "the 43 beats at 130 BPM after the ramp";
    EXPECT_NEAR(map.bpm_at_time(59.0), 130.0, 2.0);
  }
}

TEST(DrumFit, ALiveDrummerIsFittedToTheIntendedBeats) {
  DrumOptions s = drum_options(DrumStyle::lion_dance, drifting_beats(118.0, 0.03, 24.0, 0.45, 48.0), 48.0);
  s.jitter_ms = 12.0;
  s.seed = 7;
  const SynthTrack track = drum_track(s);
  const Fitted f = fit(track);
  expect_on_true_beats(f, track, "live drummer");
}

TEST(DrumFit, AQuietIntroDoesNotStretchTheFirstStep) {
  DrumOptions s = drum_options(DrumStyle::lion_dance, steady_beats(104.0, 0.2, 52.0), 52.0);
  s.silence = 2.0;
  s.intro_until = 10.0;
  s.intro_gain = 0.06;
  const SynthTrack track = drum_track(s);
  const Fitted f = fit(track);
  expect_on_true_beats(f, track, "quiet intro");
  // The first contact is on the drum's first beat or the next few, not on the first loud one.
  double first = 1e300;
  for (const ItemReport& r : f.perf.reports) {
    if (!r.contacts.empty()) first = std::min(first, r.contacts.front());
  }
  EXPECT_LT(first, track.beats.front() + 4.0 * 60.0 / 104.0) << "first contact at " << first << " s";
}

TEST(DrumFit, ADrumTooShortForTheRoutineSaysByHowManyBeats) {
  const SynthTrack track = drum_track(drum_options(DrumStyle::rock, steady_beats(100.0, 0.41, 12.0), 12.0));
  const Fitted f = fit(track);
  std::printf("short drum: overrun %g beats, %zu contacts after the recording, worst inside %.2f ms, outlasts %.2f s\n",
              f.report.overrun_beats, f.report.contacts_after, f.report.worst * 1e3, f.report.outlasts);
  EXPECT_GT(f.report.overrun_beats, 0.0);
  EXPECT_GT(f.report.contacts_after, 0u);
  EXPECT_GT(f.report.outlasts, 0.0);
  // Only the contacts inside the recording are measured, against its beats.
  double worst = 0.0;
  for (const ItemReport& r : f.perf.reports) {
    for (double c : r.contacts) {
      if (c <= track.beats.back() + 0.3) worst = std::max(worst, nearest(track.beats, c));
    }
  }
  EXPECT_LE(worst, 0.5 / f.perf.fps);
  EXPECT_LE(f.report.worst, 0.5 / f.perf.fps);
}

}  // namespace
}  // namespace meihua::audio
