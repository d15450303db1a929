#include "app/video_audio.h"

#include "audio/performance_audio.h"

#include <cstdio>

namespace meihua::app {

VideoAudio video_audio(const Performance& performance, const std::string& performance_path) {
  VideoAudio out;
  if (performance.audio.empty()) return out;
  const audio::PerformanceAudio a = audio::load_performance_audio(performance, performance_path);
  if (!a.ok()) {
    out.warning = "render: warning: " + a.error->to_string() + " (the video has no sound)";
    return out;
  }
  out.path = a.path;
  return out;
}

std::vector<std::string> audio_input_args(const VideoAudio& audio, double start, double seconds) {
  if (audio.path.empty()) return {};
  char ss[32], t[32];
  std::snprintf(ss, sizeof ss, "%.6f", start);
  std::snprintf(t, sizeof t, "%.6f", seconds);
  // "file:" keeps ffmpeg from reading the name as a protocol or an option.
  return {"-ss", ss, "-t", t, "-i", "file:" + audio.path};
}

std::vector<std::string> audio_output_args(const VideoAudio& audio, double seconds) {
  if (audio.path.empty()) return {};
  char t[32];
  std::snprintf(t, sizeof t, "%.6f", seconds);
  return {"-map", "0:v:0", "-map", "1:a:0", "-c:a", "aac", "-b:a", "160k", "-t", t};
}

}  // namespace meihua::app
