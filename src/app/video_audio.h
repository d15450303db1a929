// meihua app: the drum in a rendered video. `meihua render --video` muxes the audio a
// performance names into the MP4, cut to the rendered frames. A missing or unreadable
// audio file does not stop the render: the video is written without sound and one
// warning line says why (`meihua validate` reports the same audio as an error).
#pragma once

#include "core/performance.h"

#include <string>
#include <vector>

namespace meihua::app {

struct VideoAudio {
  std::string path;     // the audio file to mux ("" = none)
  std::string warning;  // when the performance names audio that cannot be used: one line
};
// The audio of `performance` (loaded from `performance_path`; "" for the demo), checked
// to decode.
VideoAudio video_audio(const Performance& performance, const std::string& performance_path);

// The ffmpeg arguments that add `audio.path` (when set) as the second input, from
// `start` seconds for `seconds` (after the video input), and the output options that map
// it in as AAC and make the output `seconds` long (instead of -frames:v, which would cut
// the audio short). Both empty without audio.
std::vector<std::string> audio_input_args(const VideoAudio& audio, double start, double seconds);
std::vector<std::string> audio_output_args(const VideoAudio& audio, double seconds);

}  // namespace meihua::app
