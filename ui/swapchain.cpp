#include "ui/swapchain.h"

#include <algorithm>
#include <string>

namespace meihua::ui {
namespace {

VkFormat srgb_of(VkFormat f) {
  switch (f) {
    case VK_FORMAT_B8G8R8A8_UNORM: return VK_FORMAT_B8G8R8A8_SRGB;
    case VK_FORMAT_R8G8B8A8_UNORM: return VK_FORMAT_R8G8B8A8_SRGB;
    case VK_FORMAT_A8B8G8R8_UNORM_PACK32: return VK_FORMAT_A8B8G8R8_SRGB_PACK32;
    default: return VK_FORMAT_UNDEFINED;
  }
}

VkRenderPass create_render_pass(VkDevice device, VkFormat format) {
  VkAttachmentDescription color{};
  color.format = format;
  color.samples = VK_SAMPLE_COUNT_1_BIT;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_LOAD;  // the viewport copy and background are already there
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  color.stencilLoadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;
  color.stencilStoreOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  color.initialLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.finalLayout = VK_IMAGE_LAYOUT_PRESENT_SRC_KHR;
  VkAttachmentReference ref{0, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL};
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = 1;
  subpass.pColorAttachments = &ref;
  VkSubpassDependency dep{};
  dep.srcSubpass = VK_SUBPASS_EXTERNAL;
  dep.dstSubpass = 0;
  dep.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT;
  dep.dstStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  dep.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  dep.dstAccessMask = VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = 1;
  info.pAttachments = &color;
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 1;
  info.pDependencies = &dep;
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(device, &info, nullptr, &pass));
  return pass;
}

}  // namespace

Result createSwapchain(Swapchain& sc, const render::Device& device, VkSurfaceKHR surface, uint32_t width,
                       uint32_t height, bool vsync) {
  auto set_error = [&](const std::string& m) {
    return failure(kExitNoDevice, m);
  };
  VkSurfaceCapabilitiesKHR caps{};
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(device.physical, surface, &caps));
  const VkImageUsageFlags usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  if ((caps.supportedUsageFlags & usage) != usage) return set_error("the window surface cannot be copied to and from (no TRANSFER usage)");

  if (sc.format == VK_FORMAT_UNDEFINED) {
    uint32_t n = 0;
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical, surface, &n, nullptr));
    std::vector<VkSurfaceFormatKHR> formats(n);
    VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(device.physical, surface, &n, formats.data()));
    for (const auto& f : formats) {
      if (srgb_of(f.format) != VK_FORMAT_UNDEFINED && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) {
        sc.format = f.format;
        break;
      }
    }
    if (sc.format == VK_FORMAT_UNDEFINED) return set_error("the window surface offers no 8-bit UNORM colour format");
    sc.srgb_twin = srgb_of(sc.format);
  }

  uint32_t mode_count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(device.physical, surface, &mode_count, nullptr));
  std::vector<VkPresentModeKHR> modes(mode_count);
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(device.physical, surface, &mode_count, modes.data()));
  sc.present_mode = VK_PRESENT_MODE_FIFO_KHR;
  if (!vsync) {
    for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR}) {
      if (std::find(modes.begin(), modes.end(), want) != modes.end()) {
        sc.present_mode = want;
        break;
      }
    }
  }

  VkExtent2D extent = caps.currentExtent;
  if (extent.width == 0xFFFFFFFFu) {
    extent.width = std::clamp(width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent.width == 0 || extent.height == 0) return set_error("the window is minimised");
  sc.extent = extent;
  sc.min_image_count = std::max(caps.minImageCount, 2u);
  if (caps.maxImageCount != 0) sc.min_image_count = std::min(sc.min_image_count, caps.maxImageCount);

  VkSwapchainCreateInfoKHR info{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  info.surface = surface;
  info.minImageCount = sc.min_image_count;
  info.imageFormat = sc.format;
  info.imageColorSpace = VK_COLOR_SPACE_SRGB_NONLINEAR_KHR;
  info.imageExtent = extent;
  info.imageArrayLayers = 1;
  info.imageUsage = usage;
  info.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  info.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR) ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR : caps.currentTransform;
  info.compositeAlpha = (caps.supportedCompositeAlpha & VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR) ? VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR
                                                                                         : VK_COMPOSITE_ALPHA_INHERIT_BIT_KHR;
  info.presentMode = sc.present_mode;
  info.clipped = VK_TRUE;
  info.oldSwapchain = sc.swapchain;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(device.device, &info, nullptr, &created));
  destroySwapchain(sc, device, false);
  sc.swapchain = created;

  uint32_t count = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(device.device, sc.swapchain, &count, nullptr));
  sc.images.resize(count);
  VK_CHECK(vkGetSwapchainImagesKHR(device.device, sc.swapchain, &count, sc.images.data()));
  if (!sc.render_pass) sc.render_pass = create_render_pass(device.device, sc.format);
  for (VkImage image : sc.images) {
    VkImageViewCreateInfo vi{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
    vi.image = image;
    vi.viewType = VK_IMAGE_VIEW_TYPE_2D;
    vi.format = sc.format;
    vi.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
    VkImageView view = VK_NULL_HANDLE;
    VK_CHECK(vkCreateImageView(device.device, &vi, nullptr, &view));
    sc.views.push_back(view);
    VkFramebufferCreateInfo fi{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
    fi.renderPass = sc.render_pass;
    fi.attachmentCount = 1;
    fi.pAttachments = &view;
    fi.width = extent.width;
    fi.height = extent.height;
    fi.layers = 1;
    VkFramebuffer fb = VK_NULL_HANDLE;
    VK_CHECK(vkCreateFramebuffer(device.device, &fi, nullptr, &fb));
    sc.framebuffers.push_back(fb);
  }
  return {};
}

void destroySwapchain(Swapchain& sc, const render::Device& device, bool everything) {
  for (VkFramebuffer fb : sc.framebuffers) vkDestroyFramebuffer(device.device, fb, nullptr);
  for (VkImageView v : sc.views) vkDestroyImageView(device.device, v, nullptr);
  sc.framebuffers.clear();
  sc.views.clear();
  sc.images.clear();
  if (sc.swapchain) vkDestroySwapchainKHR(device.device, sc.swapchain, nullptr);
  sc.swapchain = VK_NULL_HANDLE;
  if (everything) {
    if (sc.render_pass) vkDestroyRenderPass(device.device, sc.render_pass, nullptr);
    sc.render_pass = VK_NULL_HANDLE;
  }
}

}  // namespace meihua::ui
