// meihua render: PNG files of rendered frames (stb_image_write / stb_image from libstb).
// Pixels are RGBA8, sRGB, rows top-down, tightly packed (width * 4 bytes a row).
#pragma once

#include "render/vk_check.h"

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace meihua::render {

// Writes `path` through a temporary beside it, renamed over `path` only when the whole
// PNG is written (core/io/file_io.h: a FIFO, a device or a dangling link in its place is
// refused); Status::failed with a one-line message (what, where) on failure, `path` as it
// was. `sync`: fsync before the rename (a screenshot; the render's frames skip it). zlib
// level 1: speed over size (the headless render's PNG rate is a benchmark figure).
Status write_png(const std::string& path, uint32_t width, uint32_t height, std::span<const uint8_t> rgba,
                 bool sync = true);

// Reads `path` as RGBA8; Status::failed when it is missing or not an image.
Status read_png(const std::string& path, uint32_t& width, uint32_t& height, std::vector<uint8_t>& rgba);

}  // namespace meihua::render
