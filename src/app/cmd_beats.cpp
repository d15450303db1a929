// `meihua beats AUDIO [--json] [--tracker meihua|aubio]`: the tempo and the beat times of
// a drum recording (WAV, FLAC or OGG), with a confidence. The method is described in
// src/audio/beats.h; `--tracker aubio` runs aubio's own tempo tracker instead, for
// comparison. Also the `beats` section of `meihua bench` (see bench_beats).
#include "perf/timing.h"
#include "app/command.h"
#include "app/spawn.h"
#include "audio/beats.h"
#include "audio/decode.h"
#include "audio/synth.h"

#include <malloc.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace meihua::app {
namespace {

// Shortest text that reads back to `v` rounded to `decimals` decimals.
std::string number(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  double r = std::round(v * scale) / scale;
  if (r == 0.0) r = 0.0;  // no "-0"
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, r);
  return std::string(buf, res.ptr);
}

int run_beats(const std::string& path, bool json, const std::string& tracker) {
  // The file is streamed: its samples are analysed block by block and never all held.
  audio::AudioInfo info;
  double duration = 0.0;
  const bool aubio = tracker == "aubio";
  const audio::BeatTracking tracked =
      aubio ? audio::track_beats_aubio_file(path) : audio::track_beats_file(path, {}, &info, &duration);
  if (!tracked.result) {
    const std::string message = message_of(tracked.error);
    // Decoding errors already start with the path.
    throw CommandError(kExitUsage, message.rfind(path, 0) == 0 ? message : path + ": " + message);
  }
  const audio::BeatResult& r = *tracked.result;
  if (json) {
    // The exact shape: {"bpm": ..., "confidence": ..., "offset": ..., "beats": [...]}.
    std::string out = "{\"bpm\": " + number(r.bpm, 3) + ", \"confidence\": " + number(r.confidence, 3) +
                      ", \"offset\": " + number(r.offset, 6) + ", \"beats\": [";
    for (size_t i = 0; i < r.beats.size(); ++i) out += (i ? ", " : "") + number(r.beats[i], 6);
    out += "]}\n";
    std::fputs(out.c_str(), stdout);
    return kExitOk;
  }
  if (aubio) {
    std::printf("%s: %.2f BPM, confidence %.3f, first beat at %.3f s, %zu beats (aubio's tracker)\n", path.c_str(), r.bpm,
                r.confidence, r.offset, r.beats.size());
  } else {
    std::printf("%s: %.2f BPM, confidence %.3f, first beat at %.3f s, %zu beats (%s, %d Hz, %d channel%s, %.1f s, %zu onsets)\n",
                path.c_str(), r.bpm, r.confidence, r.offset, r.beats.size(), info.format.c_str(), info.sample_rate,
                info.channels, info.channels == 1 ? "" : "s", duration, r.onset_count);
  }
  std::string line = "beats:";
  for (double b : r.beats) line += " " + number(b, 3);
  std::printf("%s\n", line.c_str());
  return kExitOk;
}

const bool registered = register_command({"beats", "Estimate the tempo and the beat times of a drum recording (WAV, FLAC, OGG)",
    [](CLI::App& sub) {
      auto path = std::make_shared<std::string>();
      auto json = std::make_shared<bool>(false);
      auto tracker = std::make_shared<std::string>("meihua");
      sub.add_option("audio", *path, "The audio file")->required();
      sub.add_flag("--json", *json, R"(Print {"bpm": B, "confidence": C, "offset": S, "beats": [t, ...]} (seconds))");
      sub.add_option("--tracker", *tracker, "meihua (the default) or aubio (aubio's own tempo tracker, for comparison)")
          ->check(CLI::IsMember({"meihua", "aubio"}));
      return [=] { return run_beats(*path, *json, *tracker); };
    }, 58});

// The "beats" section of `meihua bench`.
//  beats_60s_ms: 60 s of the synthetic drum pattern at 120 BPM, written as a 16-bit WAV,
//  then decoded and tracked in this process: the thread's CPU time, median of the runs.
//  beats_10min_s, beats_10min_peak_mb: `meihua beats FILE --json` on 10 minutes of the
//  lion-dance drum at 120 BPM (44.1 kHz mono 16-bit WAV), run as its own process: its CPU
//  time (user + system) and its peak resident memory, the median of the runs; and
//  beats_10min_aubio_s, beats_10min_aubio_peak_mb: the same for `--tracker aubio`
//  (aubio's own source and tempo tracker on the same file).
void bench_beats(nlohmann::json& report, const BenchOptions& options) {
  // Ten minutes first, while this process is small (a measured child starts as a copy
  // of it): 30 s of the lion-dance drum (15 whole bars at 120 BPM) written twenty times.
  {
    audio::DrumOptions opts;
    opts.style = audio::DrumStyle::lion_dance;
    opts.beats = audio::steady_beats(120.0, 0.25, 30.0);
    opts.seconds = 30.0;
    char long_path[] = "/tmp/meihua_bench_beats10_XXXXXX";
    const int lfd = ::mkstemp(long_path);
    if (lfd < 0) {
      std::fprintf(stderr, "bench: beats: cannot create a temporary file in /tmp\n");
      return;
    }
    ::close(lfd);
    std::optional<Error> error;
    {
      const audio::SynthTrack part = audio::drum_track(opts);
      error = audio::write_audio_file(long_path, part.samples, part.sample_rate, audio::AudioFileFormat::wav_pcm16, 20);
    }
    if (error) {
      std::fprintf(stderr, "bench: beats: %s\n", error->message.c_str());
      ::unlink(long_path);
      return;
    }
    ::malloc_trim(0);
    const std::string self = "/proc/self/exe";
    auto measure = [&](const char* key, std::vector<std::string> argv) {
      std::vector<double> cpu, peak;
      for (int r = 0; r < (options.quick ? 1 : 3); ++r) {
        ProgramUsage usage;
        std::string why;
        const int rc = run_program(argv, &why, &usage, true);
        if (rc != 0) {
          std::fprintf(stderr, "bench: beats: %s exited %d %s\n", key, rc, why.c_str());
          return;
        }
        cpu.push_back(usage.cpu_seconds);
        peak.push_back(usage.peak_mb);
      }
      report[std::string(key) + "_s"] = bench::median(cpu);
      report[std::string(key) + "_peak_mb"] = bench::median(peak);
    };
    measure("beats_10min", {self, "beats", long_path, "--json"});
    measure("beats_10min_aubio", {self, "beats", long_path, "--json", "--tracker", "aubio"});
    ::unlink(long_path);
  }

  const audio::SynthTrack track = audio::drum_pattern(120.0, 0.3, 60.0, 44100);
  char path[] = "/tmp/meihua_bench_beats_XXXXXX";
  const int fd = ::mkstemp(path);
  if (fd < 0) {
    std::fprintf(stderr, "bench: beats: cannot create a temporary file in /tmp\n");
    return;
  }
  ::close(fd);
  if (const auto error = audio::write_audio_file(path, track.samples, track.sample_rate, audio::AudioFileFormat::wav_pcm16)) {
    std::fprintf(stderr, "bench: beats: %s\n", error->message.c_str());
    ::unlink(path);
    return;
  }
  bool ok = true;
  const double seconds = bench::median_seconds(options.quick ? 1 : 5, [&] {
    const audio::AudioResult a = audio::decode_audio_file(path);
    ok = ok && a.ok() && audio::track_beats(*a.audio).result.has_value();
  });
  ::unlink(path);
  if (ok) {
    report["beats_60s_ms"] = seconds * 1000.0;
  } else {
    std::fprintf(stderr, "bench: beats: the 60 s drum track did not decode or track\n");
  }
}

const bool bench_registered = register_bench("beats", bench_beats, 70);

}  // namespace
}  // namespace meihua::app
