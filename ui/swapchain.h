// meihua editor: the window's swapchain and the one render pass ImGui draws with.
//
// Images are B8G8R8A8_UNORM (or whatever UNORM format the surface offers first) with
// TRANSFER_DST (the 3D viewport is copied in before ImGui's pass) and TRANSFER_SRC
// (screenshots) usage. The render pass loads what is there (the copied viewport and the
// cleared background) and leaves the image ready to present.
//
// Recreate on resize, minimise (0x0: wait), DPI change or VK_ERROR_OUT_OF_DATE_KHR /
// VK_SUBOPTIMAL_KHR; the GPU must be idle with the old images (vkDeviceWaitIdle).
#pragma once

#include "render/device.h"
#include "ui/result.h"

#include <string>
#include <vector>

namespace meihua::ui {

struct Swapchain {
  VkSwapchainKHR swapchain = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  VkFormat srgb_twin = VK_FORMAT_UNDEFINED;  // the same channel order with _SRGB (for the viewport blit)
  VkExtent2D extent{};
  VkPresentModeKHR present_mode = VK_PRESENT_MODE_FIFO_KHR;
  uint32_t min_image_count = 2;
  std::vector<VkImage> images;
  std::vector<VkImageView> views;
  std::vector<VkFramebuffer> framebuffers;
  VkRenderPass render_pass = VK_NULL_HANDLE;  // kept across recreation (format is fixed)
};

// `vsync` false prefers MAILBOX / IMMEDIATE (benchmarks); FIFO otherwise.
// Fails (nothing created; exit code kExitNoDevice) when the surface offers no usable
// format or usage, or the window is minimised.
Result createSwapchain(Swapchain& result, const render::Device& device, VkSurfaceKHR surface, uint32_t width,
                       uint32_t height, bool vsync);
// Destroys images' views, framebuffers and the swapchain (the render pass survives
// unless `everything`).
void destroySwapchain(Swapchain& swapchain, const render::Device& device, bool everything);

}  // namespace meihua::ui
