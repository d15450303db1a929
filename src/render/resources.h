// meihua render: buffers, images, shader modules, memory-type choice and one-shot
// command submission. Plain handle structs with createX/destroyX pairs: the owner
// destroys them in reverse order once the GPU is done with them (after a fence or
// vkDeviceWaitIdle), because their lifetime follows the GPU, not a C++ scope.
#pragma once

#include "render/device.h"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

namespace meihua::render {

// Index of a memory type allowed by `type_bits` that has all of `flags`, or ~0u.
uint32_t selectMemoryType(const VkPhysicalDeviceMemoryProperties& memory, uint32_t type_bits, VkMemoryPropertyFlags flags);

struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  void* data = nullptr;    // persistently mapped when the memory is host visible, else null
  VkDeviceSize size = 0;   // bytes
};

// `memory_flags` are what the memory must have; DEVICE_LOCAL buffers are also mapped when
// the device offers DEVICE_LOCAL | HOST_VISIBLE (lavapipe, resizable BAR), so uploads
// skip the staging copy. Host-visible buffers are always HOST_COHERENT.
void createBuffer(Buffer& result, const Device& device, VkDeviceSize size, VkBufferUsageFlags usage,
                  VkMemoryPropertyFlags memory_flags);
void destroyBuffer(Buffer& buffer, const Device& device);

struct Image {
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VkFormat format = VK_FORMAT_UNDEFINED;
  uint32_t width = 0, height = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
};

// A 2D image with one mip level in device-local memory, and a view of it.
void createImage(Image& result, const Device& device, uint32_t width, uint32_t height, VkFormat format,
                 VkImageUsageFlags usage, VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT);
void destroyImage(Image& image, const Device& device);

VkShaderModule createShaderModule(const Device& device, std::span<const uint32_t> spirv);

// A descriptor pool sized for exactly one set of `layout` (whose bindings are `sizes`),
// and that set allocated from it. Destroying the pool frees the set.
void createSingleDescriptorSet(const Device& device, VkDescriptorSetLayout layout,
                               std::span<const VkDescriptorPoolSize> sizes, VkDescriptorPool& pool, VkDescriptorSet& set);

VkCommandPool createCommandPool(const Device& device, VkCommandPoolCreateFlags flags = 0);

// Records `record` into a fresh command buffer from `pool`, submits it and waits.
void submitAndWait(const Device& device, VkCommandPool pool, const std::function<void(VkCommandBuffer)>& record);

// Copies `bytes` bytes of `data` to `dst` at `offset`: memcpy when dst is mapped, else a
// staging buffer and a copy command (submitted and waited on).
void uploadBuffer(const Device& device, VkCommandPool pool, const Buffer& dst, const void* data, size_t bytes,
                  VkDeviceSize offset = 0);

VkImageMemoryBarrier imageBarrier(VkImage image, VkAccessFlags src_access, VkAccessFlags dst_access,
                                  VkImageLayout old_layout, VkImageLayout new_layout,
                                  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT);
VkBufferMemoryBarrier bufferBarrier(VkBuffer buffer, VkAccessFlags src_access, VkAccessFlags dst_access);

}  // namespace meihua::render
