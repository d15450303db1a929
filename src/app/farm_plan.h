// meihua app: the pieces of `meihua farm` that need no cluster - how a frame range is cut
// into chunks (one Slurm array task each), which chunks still lack frames, the sbatch
// scripts, and the manifest (DIR/farm.json) that `farm status` and `farm mux` read.
//
// A chunk is complete when every one of its frame_NNNNN.png files in DIR is a regular
// file holding a whole PNG of the planned size (signature, IHDR, and the IEND chunk at
// its end), so a task killed while writing leaves its chunk incomplete.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace meihua::app {

// The most chunks a submission may have: Slurm's default MaxArraySize is 1001, which
// allows array indices 0..1000.
constexpr int64_t kMaxFarmChunks = 1000;

// How many times a task whose render was killed by a signal requeues itself.
constexpr int kFarmSignalRetries = 3;

struct FarmChunks {
  int64_t first = 0, last = 0;  // the frame range, inclusive
  int64_t chunk = 1;            // frames per chunk, >= 1
  int64_t count() const { return (last - first) / chunk + 1; }
  int64_t chunk_first(int64_t i) const { return first + i * chunk; }
  int64_t chunk_last(int64_t i) const { return std::min(last, first + i * chunk + chunk - 1); }
};

// Whether `path` is a regular file (links followed) holding a whole PNG of width x height.
// Never opens anything but a regular file, so a FIFO named like a frame cannot hang it.
bool is_complete_png(const std::string& path, uint32_t width, uint32_t height);

// The chunks with a frame that is not a complete PNG in `dir`.
std::vector<int64_t> missing_chunks(const FarmChunks& chunks, const std::string& dir, uint32_t width, uint32_t height);
// How many frames of the range are complete PNGs in `dir`.
int64_t frames_present(const FarmChunks& chunks, const std::string& dir, uint32_t width, uint32_t height);

// Slurm's --array list for ascending indices: "0-2", "0,2,5-7".
std::string array_spec(const std::vector<int64_t>& indices);

// `text` as one word for the POSIX shell: in single quotes, each ' written as '\''.
std::string sh_quote(const std::string& text);

// The array job's script: task N renders chunk N with `render_argv` (the meihua binary,
// "render", the performance copy, --out DIR and the forwarded options; --frames is added
// by the script from $SLURM_ARRAY_TASK_ID).
std::string render_script(const FarmChunks& chunks, const std::vector<int64_t>& tasks,
                          const std::vector<std::string>& render_argv);
// The video job's script: `meihua farm mux DIR`.
std::string mux_script(const std::string& meihua, const std::string& dir);

// The FNV-1a 64-bit hash of `text`, as 16 hex digits (tells whether the performance copy
// changed between submissions).
std::string text_hash(const std::string& text);

}  // namespace meihua::app
