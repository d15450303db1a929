// The editor's screenshot: the finished swapchain image, read back, written as a PNG.
#include "ui/editor_window.h"

#include "render/image_io.h"

namespace meihua::ui {

Result write_screenshot(Window& w, const std::string& path) {
  VK_CHECK(vkWaitForFences(w.device.device, 1, &w.fence, VK_TRUE, UINT64_MAX));
  const VkExtent2D extent = w.swapchain.extent;
  std::vector<uint8_t> rgba(static_cast<size_t>(extent.width) * extent.height * 4);
  const auto* src = static_cast<const uint8_t*>(w.readback.data);
  const bool bgra = w.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM;
  for (size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i + 0] = src[i + (bgra ? 2 : 0)];
    rgba[i + 1] = src[i + 1];
    rgba[i + 2] = src[i + (bgra ? 0 : 2)];
    rgba[i + 3] = 255;
  }
  const render::Status s = render::write_png(path, extent.width, extent.height, rgba);
  if (!s) return failure(kExitFailure, "edit: " + s.message);
  return {};
}

}  // namespace meihua::ui
