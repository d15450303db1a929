// One frame of the editor's window: where the 3D image goes, the scene renderer's target,
// the frame's commands (the scene, the swapchain image cleared and the scene copied in,
// ImGui over it), submit and present.
#include "ui/editor_window.h"

#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {

// Colour images here (swapchain, the renderer's target) have one mip level and one layer.
VkImageMemoryBarrier barrier(VkImage image, VkAccessFlags src, VkAccessFlags dst, VkImageLayout from, VkImageLayout to) {
  return render::imageBarrier(image, src, dst, from, to, VK_IMAGE_ASPECT_COLOR_BIT);
}

void pipeline_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst, const VkImageMemoryBarrier& b) {
  vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
}

}  // namespace

ViewportRegion viewport_region(const Rect& pixels, VkExtent2D extent, double scale) {
  ViewportRegion v;
  v.x = std::clamp(static_cast<int32_t>(std::lround(pixels.x)), 0, static_cast<int32_t>(extent.width) - 1);
  v.y = std::clamp(static_cast<int32_t>(std::lround(pixels.y)), 0, static_cast<int32_t>(extent.height) - 1);
  v.w = static_cast<uint32_t>(std::clamp(static_cast<int64_t>(std::lround(pixels.w)), int64_t{1}, static_cast<int64_t>(extent.width) - v.x));
  v.h = static_cast<uint32_t>(std::clamp(static_cast<int64_t>(std::lround(pixels.h)), int64_t{1}, static_cast<int64_t>(extent.height) - v.y));
  v.rw = std::max(1u, static_cast<uint32_t>(std::lround(v.w * scale)));
  v.rh = std::max(1u, static_cast<uint32_t>(std::lround(v.h * scale)));
  return v;
}

Result prepare_scene_target(Window& w, const ViewportRegion& v, bool* direct) {
  const render::Device& device = w.device;
  if (!w.renderer_made) {
    render::RendererOptions ro;
    ro.width = v.rw;
    ro.height = v.rh;
    // In the swapchain's channel order, so that at scale 1 the result is copied in.
    if (w.swapchain.srgb_twin == VK_FORMAT_B8G8R8A8_SRGB) ro.color_format = VK_FORMAT_B8G8R8A8_SRGB;
    if (render::Status s = render::createSceneRenderer(w.renderer, device, ro); !s) return failure(exit_code_of(s), "edit: " + s.message);
    w.renderer_made = true;
  } else if (w.renderer.width != v.rw || w.renderer.height != v.rh) {
    vkDeviceWaitIdle(device.device);
    render::resizeSceneRenderer(w.renderer, device, v.rw, v.rh);
  }
  *direct = v.rw == v.w && v.rh == v.h && w.renderer.options.color_format == w.swapchain.srgb_twin;
  if (!*direct && (w.viewport_image.width != v.w || w.viewport_image.height != v.h)) {
    render::destroyHandle(device, w.viewport_image);
    render::createImage(w.viewport_image, device, v.w, v.h, w.swapchain.srgb_twin,
                        VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT | VK_IMAGE_USAGE_SAMPLED_BIT);  // sampled: createImage makes a view
  }
  return {};
}

void record_frame(Window& w, VkCommandBuffer cmd, uint32_t image_index, const ViewportRegion& v, bool direct, bool shoot) {
  const VkExtent2D extent = w.swapchain.extent;
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  if (w.timestamps) {
    vkCmdResetQueryPool(cmd, w.timestamps, 0, 4);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, w.timestamps, 0);
  }
  render::recordSceneFrame(w.renderer, cmd);
  if (w.timestamps) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, w.timestamps, 1);
  // The scene result (sRGB bytes) goes into the UNORM swapchain image unchanged, where
  // ImGui draws as it expects. In the swapchain's channel order and at scale 1 that is a
  // plain copy; otherwise a blit into the viewport image (swapchain order, sRGB: the
  // blit swizzles and scales, sRGB on both sides keeps the bytes), then a copy.
  const VkImage simg = w.swapchain.images[image_index];
  const VkImage copy_source = direct ? w.renderer.color.image : w.viewport_image.image;
  if (!direct) {
    const VkImage vimg = w.viewport_image.image;
    pipeline_barrier(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                     barrier(vimg, 0, VK_ACCESS_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL));
    VkImageBlit blit{};
    blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.srcOffsets[1] = {static_cast<int32_t>(w.renderer.width), static_cast<int32_t>(w.renderer.height), 1};
    blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    blit.dstOffsets[1] = {static_cast<int32_t>(v.w), static_cast<int32_t>(v.h), 1};
    vkCmdBlitImage(cmd, w.renderer.color.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, vimg, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                   1, &blit, v.rw == v.w && v.rh == v.h ? VK_FILTER_NEAREST : VK_FILTER_LINEAR);
    pipeline_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                     barrier(vimg, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
  }
  pipeline_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                   barrier(simg, 0, VK_ACCESS_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL));
  const VkClearColorValue background{{kPanelBackground.x, kPanelBackground.y, kPanelBackground.z, 1.0f}};
  const VkImageSubresourceRange range{VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
  vkCmdClearColorImage(cmd, simg, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &background, 1, &range);
  pipeline_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                   barrier(simg, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL));
  VkImageCopy copy{};
  copy.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  copy.dstOffset = {v.x, v.y, 0};
  copy.extent = {v.w, v.h, 1};
  vkCmdCopyImage(cmd, copy_source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, simg, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &copy);
  if (w.timestamps) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, w.timestamps, 2);
  pipeline_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT,
                   barrier(simg, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_COLOR_ATTACHMENT_READ_BIT | VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT,
                           VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL));
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = w.swapchain.render_pass;
  rp.framebuffer = w.swapchain.framebuffers[image_index];
  rp.renderArea.extent = extent;
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  ImGui_ImplVulkan_RenderDrawData(ImGui::GetDrawData(), cmd);
  vkCmdEndRenderPass(cmd);
  if (w.timestamps) vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, w.timestamps, 3);
  if (shoot) {
    pipeline_barrier(cmd, VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
                     barrier(simg, VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT, VK_ACCESS_TRANSFER_READ_BIT, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                             VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL));
    VkBufferImageCopy bc{};
    bc.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    bc.imageExtent = {extent.width, extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, simg, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, w.readback.buffer, 1, &bc);
    pipeline_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT,
                     barrier(simg, VK_ACCESS_TRANSFER_READ_BIT, 0, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR));
    VkBufferMemoryBarrier hb = render::bufferBarrier(w.readback.buffer, VK_ACCESS_TRANSFER_WRITE_BIT, VK_ACCESS_HOST_READ_BIT);
    vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 0, nullptr, 1, &hb, 0, nullptr);
  }
  VK_CHECK(vkEndCommandBuffer(cmd));
}

bool submit_and_present(Window& w, uint32_t image_index) {
  const VkPipelineStageFlags wait_stage = VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT;
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.waitSemaphoreCount = 1;
  submit.pWaitSemaphores = &w.acquired;
  submit.pWaitDstStageMask = &wait_stage;
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &w.cmd;
  submit.signalSemaphoreCount = 1;
  submit.pSignalSemaphores = &w.rendered[image_index];
  VK_CHECK(vkQueueSubmit(w.device.queue, 1, &submit, w.fence));
  VkPresentInfoKHR present{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  present.waitSemaphoreCount = 1;
  present.pWaitSemaphores = &w.rendered[image_index];
  present.swapchainCount = 1;
  present.pSwapchains = &w.swapchain.swapchain;
  present.pImageIndices = &image_index;
  const VkResult presented = vkQueuePresentKHR(w.device.queue, &present);
  if (presented == VK_ERROR_OUT_OF_DATE_KHR || presented == VK_SUBOPTIMAL_KHR) return false;
  if (presented != VK_SUCCESS) render::vk_check_failed(presented, "vkQueuePresentKHR", __FILE__, __LINE__);
  return true;
}

}  // namespace meihua::ui
