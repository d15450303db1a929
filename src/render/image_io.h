// meihua render: PNG files of rendered frames (stb_image_write / stb_image from libstb).
// Pixels are RGBA8, sRGB, rows top-down, tightly packed (width * 4 bytes a row).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace meihua::render {

// Writes `path`; false with a one-line `error` (what, where) on failure. zlib level 1:
// speed over size (the headless render's PNG rate is a benchmark figure).
bool write_png(const std::string& path, uint32_t width, uint32_t height, std::span<const uint8_t> rgba,
               std::string* error = nullptr);

// Reads `path` as RGBA8; false with `error` when it is missing or not an image.
bool read_png(const std::string& path, uint32_t& width, uint32_t& height, std::vector<uint8_t>& rgba,
              std::string* error = nullptr);

}  // namespace meihua::render
