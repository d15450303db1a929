// meihua audio: the drum recording a performance names ("audio" in the file). Loading it
// is separate from loading the performance, so a missing or unreadable audio file is one
// clear error and the rest of the performance stays usable (played silently, rendered
// without sound).
#pragma once

#include "audio/decode.h"
#include "core/performance.h"
#include "core/io/performance_io.h"

#include <memory>
#include <string>

namespace meihua::audio {

struct PerformanceAudio {
  std::string path;                           // the resolved path ("" when the performance names none)
  std::shared_ptr<const DecodedAudio> audio;  // set when it decoded
  // When it did not, at "/audio" (to_string(): "perf.json:4:12: /audio: drum.wav: cannot
  // open: No such file or directory"; the position when the file can be read again).
  std::optional<PerformanceError> error;
  bool named() const { return !path.empty(); }
  bool ok() const { return audio != nullptr; }
};

// Resolves `performance.audio` against `performance_path`'s folder and decodes it.
PerformanceAudio load_performance_audio(const Performance& performance, const std::string& performance_path);

}  // namespace meihua::audio
