#include "app/farm_plan.h"

#include "app/render_command.h"
#include "core/io/file_io.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace meihua::app {

namespace {

uint32_t big_endian32(const unsigned char* p) {
  return (uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | uint32_t{p[3]};
}

}  // namespace

bool is_complete_png(const std::string& path, uint32_t width, uint32_t height) {
  if (check_regular_file(path)) return false;
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return false;
  const std::streamoff size = in.tellg();
  // Signature (8), IHDR (8 + 13 + 4), at least one IDAT (12 + data) and IEND (12).
  if (size < 8 + 25 + 12 + 12) return false;
  std::array<unsigned char, 24> head{};
  in.seekg(0);
  if (!in.read(reinterpret_cast<char*>(head.data()), head.size())) return false;
  static const unsigned char kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (std::memcmp(head.data(), kSignature, 8) != 0 || std::memcmp(head.data() + 12, "IHDR", 4) != 0) return false;
  if (big_endian32(head.data() + 16) != width || big_endian32(head.data() + 20) != height) return false;
  std::array<unsigned char, 12> tail{};
  in.seekg(size - 12);
  if (!in.read(reinterpret_cast<char*>(tail.data()), tail.size())) return false;
  static const unsigned char kIend[12] = {0, 0, 0, 0, 'I', 'E', 'N', 'D', 0xae, 0x42, 0x60, 0x82};
  return std::memcmp(tail.data(), kIend, 12) == 0;
}

std::vector<int64_t> missing_chunks(const FarmChunks& chunks, const std::string& dir, uint32_t width, uint32_t height) {
  std::vector<int64_t> missing;
  for (int64_t i = 0; i < chunks.count(); ++i) {
    for (int64_t f = chunks.chunk_first(i); f <= chunks.chunk_last(i); ++f) {
      if (!is_complete_png((std::filesystem::path(dir) / frame_file_name(f)).string(), width, height)) {
        missing.push_back(i);
        break;
      }
    }
  }
  return missing;
}

int64_t frames_present(const FarmChunks& chunks, const std::string& dir, uint32_t width, uint32_t height) {
  int64_t n = 0;
  for (int64_t f = chunks.first; f <= chunks.last; ++f) {
    if (is_complete_png((std::filesystem::path(dir) / frame_file_name(f)).string(), width, height)) ++n;
  }
  return n;
}

std::string array_spec(const std::vector<int64_t>& indices) {
  std::string out;
  for (size_t i = 0; i < indices.size();) {
    size_t j = i;
    while (j + 1 < indices.size() && indices[j + 1] == indices[j] + 1) ++j;
    if (!out.empty()) out += ',';
    out += std::to_string(indices[i]);
    if (j > i) out += '-' + std::to_string(indices[j]);
    i = j + 1;
  }
  return out;
}

std::string sh_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

std::string render_script(const FarmChunks& chunks, const std::vector<int64_t>& tasks,
                          const std::vector<std::string>& render_argv) {
  const std::string first = std::to_string(chunks.first), last = std::to_string(chunks.last),
                    chunk = std::to_string(chunks.chunk);
  std::string s = "#!/bin/sh\n";
  s += "# meihua farm: frames " + first + ".." + last + " in chunks of " + chunk +
       "; array task N renders chunk N,\n# frames " + first + " + " + chunk + "N .. " + first + " + " + chunk +
       "N + " + std::to_string(chunks.chunk - 1) + " (at most " + last + ").\n";
  s += "#SBATCH --job-name=meihua-render\n";
  s += "#SBATCH --array=" + array_spec(tasks) + "\n";
  s += "#SBATCH --requeue\n";
  s += "#SBATCH --ntasks=1\n";
  s += "set -u\n";
  s += "chunk=${SLURM_ARRAY_TASK_ID:?is set by sbatch --array}\n";
  s += "first=$((" + first + " + chunk * " + chunk + "))\n";
  s += "last=$((first + " + std::to_string(chunks.chunk - 1) + "))\n";
  s += "if [ \"$last\" -gt " + last + " ]; then last=" + last + "; fi\n";
  for (size_t i = 0; i < render_argv.size(); ++i) {
    if (i > 0) s += ' ';
    s += sh_quote(render_argv[i]);
  }
  s += " --frames \"$first:$last\"\n";
  s += "status=$?\n";
  s += "# A render killed by a signal (the OOM killer, a watchdog) goes back in the queue, up to\n"
       "# " + std::to_string(kFarmSignalRetries) + " times: Slurm requeues the task itself (--requeue, as after a node failure)\n"
       "# and ends this shell. A render that failed on its own (bad input) would fail again.\n";
  s += "if [ \"$status\" -gt 128 ] && [ \"${SLURM_RESTART_COUNT:-0}\" -lt " + std::to_string(kFarmSignalRetries) +
       " ] && command -v scontrol >/dev/null; then\n";
  s += "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\" && sleep 600\n";
  s += "fi\n";
  s += "exit \"$status\"\n";
  return s;
}

std::string mux_script(const std::string& meihua, const std::string& dir) {
  std::string s = "#!/bin/sh\n";
  s += "# meihua farm: encodes the frames and the drum into the video once every chunk is rendered.\n";
  s += "#SBATCH --job-name=meihua-video\n";
  s += "#SBATCH --ntasks=1\n";
  s += "exec " + sh_quote(meihua) + " farm mux " + sh_quote(dir) + "\n";
  return s;
}

std::string text_hash(const std::string& text) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace meihua::app
