// meihua core: the performance file's tempo map and audio reference, read and written
// here so performance_io.cpp only calls in (docs/performance_format.md, "Tempo and audio").
//
//   "tempo": {"bpm": 120, "first_beat": 0.41, "beats_per_bar": 4, "changes": [{"beat": 32, "bpm": 126}]},
//   "audio": "drum.flac",
//
// Both optional. The audio path is kept as written (relative paths are relative to the
// performance file's folder; see resolve_audio_path); whether the file exists and decodes
// is checked by whoever loads the audio, never by the performance loader, so a missing
// drum never keeps the rest of the performance from loading.
#pragma once

#include "core/io/performance_io.h"


#include <string>
#include <string_view>
#include <vector>

namespace meihua {

// Reads "tempo" and "audio" from the document's root object into `perf`, appending every
// problem to `errors` located through `index` (file:line:col: /tempo/bpm: ...).
void read_tempo_fields(const JsonValue& root, const JsonPositionIndex& index, std::string_view file,
                       Performance& perf, std::vector<PerformanceError>& errors);

// Appends the canonical lines for "tempo" and "audio" (each only when set), each line
// `  "name": value,\n`, to go after "g" and before "poles".
void write_tempo_fields(std::string& out, const Performance& perf);

// The audio file a performance at `performance_path` names: `audio` itself when absolute,
// else relative to the performance file's folder. "" when `audio` is empty.
std::string resolve_audio_path(std::string_view performance_path, std::string_view audio);

}  // namespace meihua
