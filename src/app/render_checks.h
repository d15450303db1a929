// meihua app: checking what `meihua render` is asked for before any work starts: the
// frame range (64-bit, so 0:99999999999 is read as written and refused as such), the
// image size (each side 1..16384, no wrap-around of 4294967297 to 1), the rate, and the
// memory the size needs against the memory this machine has.
#pragma once

#include "app/command.h"

#include <sys/resource.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

namespace meihua::app {

constexpr uint32_t kMaxRenderSide = 16384;

inline bool parse_u64(std::string_view s, uint64_t& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return !s.empty() && r.ec == std::errc() && r.ptr == s.data() + s.size();
}

// "A:B" with 0 <= A <= B, as 64-bit numbers.
inline void parse_frame_range(const std::string& text, int64_t& first, int64_t& last) {
  const size_t colon = text.find(':');
  uint64_t a = 0, b = 0;
  if (colon == std::string::npos || !parse_u64(std::string_view(text).substr(0, colon), a) ||
      !parse_u64(std::string_view(text).substr(colon + 1), b) || a > INT64_MAX || b > INT64_MAX) {
    throw CommandError(kExitUsage, "render: --frames '" + text + "' is not A:B (e.g. 0:89)");
  }
  if (b < a) throw CommandError(kExitUsage, "render: --frames " + text + " needs 0 <= A <= B");
  first = static_cast<int64_t>(a);
  last = static_cast<int64_t>(b);
}

// "WxH", each 1..kMaxRenderSide.
inline void parse_image_size(const std::string& text, unsigned& width, unsigned& height) {
  const size_t x = text.find('x');
  uint64_t w = 0, h = 0;
  if (x == std::string::npos || !parse_u64(std::string_view(text).substr(0, x), w) ||
      !parse_u64(std::string_view(text).substr(x + 1), h) || w == 0 || h == 0) {
    throw CommandError(kExitUsage, "render: --size '" + text + "' is not WxH (e.g. 1280x720)");
  }
  if (w > kMaxRenderSide || h > kMaxRenderSide) {
    throw CommandError(kExitUsage, "render: --size " + text + " is out of range (1.." + std::to_string(kMaxRenderSide) +
                                       " each)");
  }
  width = static_cast<unsigned>(w);
  height = static_cast<unsigned>(h);
}

// What a render holds at once, for the memory estimate below.
struct RenderMemoryPlan {
  uint32_t width = 1280, height = 720;
  uint32_t samples = 1;        // MSAA samples (--quality final: 4)
  uint32_t shadow_size = 1024; // shadow map texels per side (--quality final: 4096)
  unsigned png_workers = 1;    // PNG encoding threads
  int64_t frames = 1;          // frames rendered
};

// An upper bound of the memory (peak resident set) `meihua render` needs, in bytes, for a
// CPU device (lavapipe keeps every image in ordinary memory; on a GPU the images are in
// video memory and the process needs less). Per pixel:
//   colour + depth targets, 8 bytes a sample; the MSAA resolve target, 4; the read-back
//   buffer, 4;
//   the RGBA frames alive at once, 4 bytes each: the one just read back, the PNG queue
//   (2 per worker) and one being encoded by each worker - at most 3 x workers + 1;
//   each encoding worker's scratch, 8 (stb's filtered rows, 4, and its deflate output);
// plus two shadow maps of 2 bytes a texel (D16) and 140 MiB for the driver (LLVM), the
// scene and the program. It is meant to be a little above what a render takes, never
// below it: docs/hardening.md compares it with measured peaks.
inline uint64_t render_memory_bytes(const RenderMemoryPlan& p) {
  const uint64_t pixels = uint64_t{p.width} * p.height;
  const uint64_t frames = p.frames > 0 ? static_cast<uint64_t>(p.frames) : 1;
  const uint64_t workers = std::max(1u, p.png_workers);
  const uint64_t targets = uint64_t{p.samples} * 8 + (p.samples > 1 ? 4 : 0) + 4;
  const uint64_t frames_alive = std::min<uint64_t>(frames, 3 * workers + 1);
  const uint64_t encoding = std::min<uint64_t>(frames, workers);
  const uint64_t per_pixel = targets + frames_alive * 4 + encoding * 8;
  const uint64_t shadow = 2 * uint64_t{p.shadow_size} * p.shadow_size * 2;
  return pixels * per_pixel + shadow + (uint64_t{140} << 20);
}

// What this process may still allocate: MemAvailable, lowered by an address-space or
// data ulimit. nullopt when nothing says.
inline std::optional<uint64_t> available_memory_bytes() {
  std::optional<uint64_t> avail;
  std::ifstream meminfo("/proc/meminfo");
  std::string key;
  uint64_t kb = 0;
  std::string unit;
  while (meminfo >> key >> kb >> unit) {
    if (key == "MemAvailable:") {
      avail = kb * 1024;
      break;
    }
  }
  // The address-space limit counts what is mapped already (the Vulkan driver maps a lot).
  uint64_t mapped = 0;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmSize:", 0) == 0) mapped = std::strtoull(line.c_str() + 7, nullptr, 10) * 1024;
  }
  for (int resource : {RLIMIT_AS, RLIMIT_DATA}) {
    rlimit lim{};
    if (::getrlimit(resource, &lim) == 0 && lim.rlim_cur != RLIM_INFINITY) {
      uint64_t l = static_cast<uint64_t>(lim.rlim_cur);
      if (resource == RLIMIT_AS) l = l > mapped ? l - mapped : 0;
      avail = avail ? std::min(*avail, l) : l;
    }
  }
  return avail;
}

inline std::string gigabytes(uint64_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GB", static_cast<double>(bytes) / 1e9);
  return buf;
}

// Refuses (exit 2) a size whose render would not fit in the memory this machine has.
inline void check_render_memory(const RenderMemoryPlan& plan) {
  const uint64_t need = render_memory_bytes(plan);
  const auto have = available_memory_bytes();
  if (have && need > *have) {
    throw CommandError(kExitUsage, "render: --size " + std::to_string(plan.width) + "x" + std::to_string(plan.height) +
                                       (plan.samples > 1 ? " at --quality final" : "") + " needs about " +
                                       gigabytes(need) + " of memory; this machine has " +
                                       gigabytes(*have) + " available (choose a smaller --size)");
  }
}

}  // namespace meihua::app
