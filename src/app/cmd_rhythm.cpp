// `meihua rhythm [FILE] [--audio AUDIO] [--bpm B] [--offset S] [--exaggerate X]
// [--fit-to-drum] --write OUT`: sets a performance's tempo map, drum recording and
// rhythm controls, regenerates its routine and writes it (an atomic save). Without FILE,
// the built-in demo.
//
//   --audio AUDIO   the drum (WAV, FLAC, OGG): named in the file (relative to OUT's
//                   folder), and its tempo and first beat become the tempo map unless
//                   --bpm / --offset say otherwise
//   --bpm B         the tempo, 20..400 BPM (tempo changes are dropped)
//   --offset S      the first beat's time, seconds
//   --exaggerate X  the whole routine's exaggeration, 0..2 (1 = as designed)
//   --fit-to-drum   retime the routine so every foot contact and landing falls on a beat:
//                   the drum's beats (--audio, or the audio the file names), else the
//                   tempo map's; the items give beats so the routine ends by the drum's
//                   last beat when they can, else the line says by how many beats it
//                   overruns
//
// Changing the tempo keeps every item's length in beats (defaults are first converted
// at the tempo the file had). Prints one line of what it wrote, then one line per item
// whose exaggeration had to be clamped. Bad arguments or input: one line, exit 2;
// a failed write: exit 1.
#include "perf/timing.h"
#include "app/arg_checks.h"
#include "app/command.h"
#include "app/performance_input.h"
#include "audio/beats.h"
#include "audio/decode.h"
#include "audio/performance_audio.h"
#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/rhythm/rhythm.h"

#include <cstdio>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace meihua::app {
namespace {

struct RhythmOptions {
  std::string file, audio, write;
  std::optional<double> bpm, offset;
  std::optional<float> exaggerate;
  bool fit = false;
};

// The audio path as the written file should name it: relative to OUT's folder when
// given relative (to the working folder).
std::string audio_path_for(const std::string& audio, const std::string& out) {
  namespace fs = std::filesystem;
  const fs::path a(audio);
  if (a.is_absolute()) return audio;
  std::error_code ec;
  const fs::path folder = fs::absolute(fs::path(out), ec).parent_path();
  const fs::path abs = fs::absolute(a, ec);
  if (ec) return audio;
  const fs::path rel = abs.lexically_relative(folder);
  return rel.empty() ? abs.string() : rel.string();
}

audio::BeatResult track(const audio::DecodedAudio& decoded, const std::string& path) {
  const audio::BeatTracking tracked = audio::track_beats(decoded);
  if (!tracked.result) throw CommandError(kExitUsage, "rhythm: " + path + ": " + message_of(tracked.error));
  return *tracked.result;
}

int run_rhythm(const RhythmOptions& o) {
  static const Skeleton skeleton;
  std::optional<Performance> loaded = load_performance_or_demo(o.file);
  if (!loaded) return kExitUsage;
  Performance perf = std::move(*loaded);
  // The keys as the file has them (hand edits included) are what the edits are kept from.
  const Performance old = perf;

  // The drum: decoded only when named on the command line or needed for the fit.
  std::optional<audio::BeatResult> drum;
  if (!o.audio.empty()) {
    const audio::AudioResult decoded = audio::decode_audio_file(o.audio);
    if (!decoded.ok()) throw CommandError(kExitUsage, "rhythm: --audio: " + message_of(decoded.error));
    drum = track(*decoded.audio, o.audio);
    perf.audio = audio_path_for(o.audio, o.write);
  } else if (o.fit && !perf.audio.empty()) {
    const audio::PerformanceAudio a = audio::load_performance_audio(perf, o.file);
    if (!a.ok()) throw CommandError(kExitUsage, "rhythm: --fit-to-drum: " + a.error->to_string());
    drum = track(*a.audio, a.path);
  }

  // Fitting to a drum takes the beats from the drum: a tempo given as well would be
  // silently overridden, so the pair is refused.
  if (o.fit && drum && (o.bpm || o.offset)) {
    throw CommandError(kExitUsage, std::string("rhythm: ") + (o.bpm ? "--bpm" : "--offset") +
                                       " and --fit-to-drum with a drum do not go together: the fit takes its beats from "
                                       "the drum (drop " + (o.bpm ? "--bpm" : "--offset") + ", or --fit-to-drum)");
  }

  // The tempo map.
  TempoSettings s = performance_tempo(perf).settings();
  bool tempo_changed = false;
  if (drum && !o.bpm && !o.offset) {
    s.bpm = std::clamp(drum->bpm, kMinBpm, kMaxBpm);
    s.first_beat = drum->offset;
    s.changes.clear();
    tempo_changed = true;
  }
  if (o.bpm) {
    s.bpm = *o.bpm;
    s.changes.clear();
    tempo_changed = true;
  }
  if (o.offset) {
    s.first_beat = *o.offset;
    tempo_changed = true;
  }
  if (auto bad = check_tempo(s)) throw CommandError(kExitUsage, "rhythm: " + bad->to_string());

  if (o.exaggerate) perf.exaggerate = *o.exaggerate;
  if (tempo_changed) {
    if (auto e = set_tempo(perf, skeleton, TempoMap(s))) throw CommandError(kExitUsage, "rhythm: " + e->message);
  } else {
    Performance next = perf;
    if (auto e = regenerate_rhythm(old, next, skeleton)) throw CommandError(kExitUsage, "rhythm: " + e->message);
    perf = std::move(next);
  }

  std::string fitted;
  if (o.fit) {
    std::vector<double> beats;
    if (drum) {
      beats = drum->beats;
    } else {
      // The tempo map's beats from the first one to well past the routine's end.
      const TempoMap tempo = performance_tempo(perf);
      const double end = perf.timeline.duration() * 2.0 + 8.0 * 60.0 / kMinBpm;
      for (double b = std::max(0.0, std::ceil(tempo.beat_at(0.0))); tempo.time_at(b) <= end && beats.size() < 100000;
           b += 1.0) {
        beats.push_back(tempo.time_at(b));
      }
    }
    const FitReport fit = fit_to_beats(perf, skeleton, beats);
    if (fit.error) throw CommandError(kExitUsage, "rhythm: --fit-to-drum: " + fit.error->message);
    char buf[256];
    std::snprintf(buf, sizeof buf, "; fitted %zu items to %zu %s beats, worst contact %.4f s from a beat", fit.items,
                  beats.size(), drum ? "drum" : "tempo", fit.worst);
    fitted = buf;
    if (fit.overrun_beats > 0.0) {
      std::snprintf(buf, sizeof buf,
                    " (even at its shortest the routine overruns the drum by %g beats, %.1f s at its last tempo; %zu contacts after the recording are not counted)",
                    fit.overrun_beats, fit.outlasts, fit.contacts_after);
      fitted += buf;
    }
  }

  // A result that is no valid performance (longer than 24 h, say) is bad input, exit 2; a
  // failed write exit 1.
  if (const std::vector<PerformanceError> problems = check_performance(perf); !problems.empty()) {
    throw CommandError(kExitUsage, "rhythm: not saving " + o.write + ": the result is not a valid performance: " +
                                       problems.front().Error::to_string());
  }
  if (auto err = save_performance(perf, o.write)) throw CommandError(kExitFailure, "rhythm: " + err->message);
  const TempoMap tempo = performance_tempo(perf);
  const TempoSettings& t = tempo.settings();
  const std::string changes = t.changes.empty() ? "" : ", " + std::to_string(t.changes.size()) + " tempo changes";
  std::printf("wrote %s: %zu items, %zu keys, %.3f s at %.2f BPM (first beat %.3f s%s), exaggeration %g%s\n",
              o.write.c_str(), perf.routine.size(), perf.timeline.key_count(), perf.timeline.duration(), t.bpm,
              t.first_beat, changes.c_str(), static_cast<double>(perf.exaggerate), fitted.c_str());
  for (size_t i = 0; i < perf.reports.size(); ++i) {
    if (perf.reports[i].clamp.empty()) continue;
    const RoutineItem& it = perf.routine[i];
    std::printf("routine[%zu] (%s %s): %s\n", i, std::string(routine_kind_name(it.kind)).c_str(), it.name.c_str(),
                perf.reports[i].clamp.c_str());
  }
  return kExitOk;
}

const bool registered = register_command({"rhythm",
    "Set the tempo, drum audio and exaggeration of a performance, optionally fit it to the drum, and write it",
    [](CLI::App& sub) {
      auto o = std::make_shared<RhythmOptions>();
      auto bpm = std::make_shared<double>(0.0);
      auto offset = std::make_shared<double>(0.0);
      auto exaggerate = std::make_shared<double>(1.0);
      sub.add_option("file", o->file, "The performance file (default: the built-in demo)")
          ->check(non_empty("FILE"));
      sub.add_option("--audio", o->audio, "The drum recording (WAV, FLAC, OGG) to name and take the tempo from")
          ->check(non_empty("--audio FILE"));
      auto* b = sub.add_option("--bpm", *bpm, "Tempo, beats per minute")->check(finite_in(kMinBpm, kMaxBpm, "BPM"));
      auto* f = sub.add_option("--offset", *offset, "Time of the first beat, seconds")
                    ->check(finite_in(-kMaxFirstBeatSeconds, kMaxFirstBeatSeconds, "seconds"));
      auto* x = sub.add_option("--exaggerate", *exaggerate, "Exaggeration of the whole routine (1 = as designed)")
                    ->check(finite_in(0.0, kMaxExaggeration, "(1 = as designed)"));
      sub.add_flag("--fit-to-drum", o->fit, "Retime the routine so every foot contact and landing falls on a beat");
      sub.add_option("--write", o->write, "Where to write the performance")->required()->check(non_empty("--write FILE"));
      return [=] {
        RhythmOptions run = *o;
        // (+ 0.0: "-0" is 0, and printed so.)
        if (b->count()) run.bpm = *bpm + 0.0;
        if (f->count()) run.offset = *offset + 0.0;
        if (x->count()) run.exaggerate = static_cast<float>(*exaggerate + 0.0);
        return run_rhythm(run);
      };
    }, 57});

// `meihua bench` section "rhythm": regeneration after a rhythm change on the 1000-key
// routine of `meihua demo --min-keys 1000` (lengths pinned to beats first, as `meihua
// rhythm` does): the tempo halved (rhythm_tempo_regenerate_ms), the exaggeration raised
// to 1.5 with its clamps (rhythm_exaggerate_regenerate_ms), and the whole set_tempo()
// call with its pinning and the hand-edit bookkeeping (rhythm_set_tempo_ms), and the
// exaggeration changed as the editor does it, a hand edit kept (rhythm_exaggerate_edit_ms). The
// thread's CPU time, median of the runs.
void bench_rhythm(nlohmann::json& report, const BenchOptions& options) {
  static const Skeleton skeleton;
  Performance demo = make_demo_performance();
  if (lengthen_demo(demo, 1000) || pin_item_beats(demo, skeleton)) {
    std::fprintf(stderr, "bench: rhythm: the 1000-key demo does not generate\n");
    return;
  }
  const int runs = options.quick ? 3 : 9;
  report["rhythm_keys"] = demo.timeline.key_count();
  auto time = [&](const char* key, auto change) {
    std::vector<double> times;
    bool ok = true;
    for (int r = 0; r < runs + 1; ++r) {
      Performance doc = demo;
      const double t0 = bench::thread_seconds();
      ok = change(doc) && ok;
      if (r > 0) times.push_back(bench::thread_seconds() - t0);
    }
    report[key] = ok ? bench::median(times) * 1e3 : -1.0;  // -1: it did not generate
  };
  TempoSettings half;
  half.bpm = kDefaultBpm / 2.0;
  time("rhythm_tempo_regenerate_ms", [&](Performance& doc) {
    doc.tempo = TempoMap(half);
    return !generate_timeline(doc, skeleton);
  });
  time("rhythm_exaggerate_regenerate_ms", [&](Performance& doc) {
    doc.exaggerate = 1.5f;
    return !generate_timeline(doc, skeleton);
  });
  time("rhythm_set_tempo_ms", [&](Performance& doc) { return !set_tempo(doc, skeleton, TempoMap(half)); });
  // The exaggeration as the editor's slider changes it: regenerated with the hand edits
  // carried over (one of them here, a pelvis key lowered 2 cm).
  Performance edited = demo;
  edited.timeline.track(TrackId::pelvis).keys[10].position.y -= 0.02f;
  time("rhythm_exaggerate_edit_ms", [&](Performance&) {
    Performance next = edited;
    next.exaggerate = 1.5f;
    return !regenerate_rhythm(edited, next, skeleton) && next.edits.size() == 1;
  });
}

const bool bench_registered = register_bench("rhythm", bench_rhythm, 72);

}  // namespace
}  // namespace meihua::app
