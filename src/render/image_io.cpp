#include "render/image_io.h"

#include <stb_image.h>
#include <stb_image_write.h>

#include "core/io/file_io.h"

#include <limits>

namespace meihua::render {

Status write_png(const std::string& path, uint32_t width, uint32_t height, std::span<const uint8_t> rgba, bool sync) {
  if (width == 0 || height == 0 || rgba.size() < size_t(width) * height * 4 ||
      width > static_cast<uint32_t>(std::numeric_limits<int>::max() / 4)) {
    return Status::error(Status::failed, path + ": image size " + std::to_string(width) + "x" + std::to_string(height) +
                                             " does not match its pixels");
  }
  // stb's own deflate: level 1 is several times faster than its default 8 on frames.
  stbi_write_png_compression_level = 1;
  // The whole PNG is encoded in memory (stb does that in any case) and saved like every
  // file meihua writes: a temporary beside `path`, each write and the close checked,
  // renamed over `path` only when complete (core/io/file_io.h). Frames skip the fsync.
  AtomicFile file;
  if (auto e = file.open(path, sync)) return Status::error(Status::failed, e->message);
  struct Sink {
    AtomicFile* file;
    std::optional<Error> error;
  } sink{&file, std::nullopt};
  const int ok = stbi_write_png_to_func(
      [](void* context, void* data, int size) {
        auto* s = static_cast<Sink*>(context);
        if (!s->error && size > 0) s->error = s->file->write(std::string_view(static_cast<const char*>(data), static_cast<size_t>(size)));
      },
      &sink, static_cast<int>(width), static_cast<int>(height), 4, rgba.data(), static_cast<int>(width * 4));
  if (sink.error) return Status::error(Status::failed, sink.error->message);
  if (!ok) return Status::error(Status::failed, path + ": cannot encode the PNG (out of memory)");
  if (auto e = file.commit()) return Status::error(Status::failed, e->message);
  return Status::success();
}

Status read_png(const std::string& path, uint32_t& width, uint32_t& height, std::vector<uint8_t>& rgba) {
  int w = 0, h = 0, channels = 0;
  stbi_uc* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  if (!data) {
    return Status::error(Status::failed, path + ": cannot read image (" + stbi_failure_reason() + ")");
  }
  width = static_cast<uint32_t>(w);
  height = static_cast<uint32_t>(h);
  rgba.assign(data, data + size_t(w) * size_t(h) * 4);
  stbi_image_free(data);
  return Status::success();
}

}  // namespace meihua::render
