// `meihua beats AUDIO [--json]`: the tempo and the beat times of a drum recording (WAV,
// FLAC or OGG), with a confidence. The method is described in src/audio/beats.h.
// Also the `beats` section of `meihua bench`: beats_60s_ms, decoding and tracking a 60 s
// drum track.
#include "perf/timing.h"
#include "app/command.h"
#include "audio/beats.h"
#include "audio/decode.h"
#include "audio/synth.h"

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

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

int run_beats(const std::string& path, bool json) {
  const audio::AudioResult decoded = audio::decode_audio_file(path);
  if (!decoded.ok()) throw CommandError(kExitUsage, message_of(decoded.error));
  const audio::BeatTracking tracked = audio::track_beats(*decoded.audio);
  if (!tracked.result) throw CommandError(kExitUsage, path + ": " + message_of(tracked.error));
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
  const audio::DecodedAudio& a = *decoded.audio;
  std::printf("%s: %.2f BPM, confidence %.3f, first beat at %.3f s, %zu beats (%s, %d Hz, %d channel%s, %.1f s, %zu onsets)\n",
              path.c_str(), r.bpm, r.confidence, r.offset, r.beats.size(), a.format.c_str(), a.sample_rate,
              a.channels, a.channels == 1 ? "" : "s", a.duration(), r.onset_count);
  std::string line = "beats:";
  for (double b : r.beats) line += " " + number(b, 3);
  std::printf("%s\n", line.c_str());
  return kExitOk;
}

const bool registered = register_command({"beats", "Estimate the tempo and the beat times of a drum recording (WAV, FLAC, OGG)",
    [](CLI::App& sub) {
      auto path = std::make_shared<std::string>();
      auto json = std::make_shared<bool>(false);
      sub.add_option("audio", *path, "The audio file")->required();
      sub.add_flag("--json", *json, R"(Print {"bpm": B, "confidence": C, "offset": S, "beats": [t, ...]} (seconds))");
      return [=] { return run_beats(*path, *json); };
    }, 58});

// 60 s of the synthetic drum pattern at 120 BPM, written as a 16-bit WAV, then decoded
// and tracked: the thread's CPU time, median of the runs.
void bench_beats(nlohmann::json& report, const BenchOptions& options) {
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
