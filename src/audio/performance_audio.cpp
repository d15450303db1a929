#include "audio/performance_audio.h"

#include "core/io/file_io.h"
#include "core/io/performance_io.h"
#include "core/io/tempo_io.h"


namespace meihua::audio {
namespace {

// Where "audio" sits in the performance file, read again (bounded like the loader).
TextPosition audio_position(const std::string& performance_path) {
  std::string text;
  if (read_regular_file(performance_path, kMaxPerformanceFileBytes, text)) return {};
  JsonPositionIndex index;
  if (build_json_position_index(text, index)) return {};
  return index.find("/audio");
}

}  // namespace

PerformanceAudio load_performance_audio(const Performance& performance, const std::string& performance_path) {
  PerformanceAudio out;
  out.path = resolve_audio_path(performance_path, performance.audio);
  if (out.path.empty()) return out;
  AudioResult r = decode_audio_file(out.path);
  if (r.ok()) {
    out.audio = std::make_shared<const DecodedAudio>(std::move(*r.audio));
    return out;
  }
  PerformanceError e;
  e.file = performance_path;
  e.position = audio_position(performance_path);
  e.pointer = "/audio";
  e.message = r.error ? r.error->message : "cannot decode";
  out.error = std::move(e);
  return out;
}

}  // namespace meihua::audio
