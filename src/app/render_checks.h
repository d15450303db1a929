// meihua app: checking what `meihua render` is asked for before any work starts: the
// frame range (64-bit, so 0:99999999999 is read as written and refused as such), the
// image size (each side 1..16384, no wrap-around of 4294967297 to 1), the rate, and the
// memory the size needs against the memory this machine has.
#pragma once

#include "app/command.h"

#include <sys/resource.h>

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

// Memory a render of w x h needs: per pixel the colour and depth targets and the
// read-back buffer on the device (lavapipe keeps them in ordinary memory), the frame in
// the loop, and the frames queued to or being encoded by each PNG worker (RGBA plus
// stb's filtered rows and output); plus a fixed part for the scene and the driver.
inline uint64_t render_memory_bytes(uint32_t w, uint32_t h, unsigned png_workers) {
  const uint64_t pixels = uint64_t{w} * h;
  const uint64_t per_pixel = 4 + 4 + 4 + 4 + uint64_t{png_workers} * 3 * 4 + uint64_t{png_workers} * 6;
  return pixels * per_pixel + (uint64_t{256} << 20);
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
inline void check_render_memory(uint32_t w, uint32_t h, unsigned png_workers) {
  const uint64_t need = render_memory_bytes(w, h, png_workers);
  const auto have = available_memory_bytes();
  if (have && need > *have) {
    throw CommandError(kExitUsage, "render: --size " + std::to_string(w) + "x" + std::to_string(h) + " needs about " +
                                       gigabytes(need) + " of memory; this machine has " + gigabytes(*have) +
                                       " available (choose a smaller --size)");
  }
}

}  // namespace meihua::app
