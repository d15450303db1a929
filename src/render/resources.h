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

// A descriptor set layout of `bindings`, and a pipeline layout of that one set and one
// push-constant range.
void createLayouts(const Device& device, std::span<const VkDescriptorSetLayoutBinding> bindings, VkPushConstantRange push,
                   VkDescriptorSetLayout& set_layout, VkPipelineLayout& pipeline_layout);

VkCommandPool createCommandPool(const Device& device, VkCommandPoolCreateFlags flags = 0);
VkCommandBuffer allocateCommandBuffer(const Device& device, VkCommandPool pool);
VkFence createFence(const Device& device, VkFenceCreateFlags flags = 0);
VkSemaphore createSemaphore(const Device& device);
// A pool of `count` timestamp queries, or null when the queue cannot write timestamps.
VkQueryPool createTimestampPool(const Device& device, uint32_t count);

// Destroys a handle (or a Buffer or Image) if it is not null, and nulls it. Owners list
// what they hold in one call, `destroyHandles(device, a, b, c)`, in the order given.
void destroyHandle(const Device& device, VkPipeline& handle);
void destroyHandle(const Device& device, VkPipelineLayout& handle);
void destroyHandle(const Device& device, VkDescriptorSetLayout& handle);
void destroyHandle(const Device& device, VkDescriptorPool& handle);
void destroyHandle(const Device& device, VkBufferView& handle);
void destroyHandle(const Device& device, VkSampler& handle);
void destroyHandle(const Device& device, VkCommandPool& handle);
void destroyHandle(const Device& device, VkFence& handle);
void destroyHandle(const Device& device, VkSemaphore& handle);
void destroyHandle(const Device& device, VkQueryPool& handle);
void destroyHandle(const Device& device, VkShaderModule& handle);
void destroyHandle(const Device& device, Buffer& buffer);
void destroyHandle(const Device& device, Image& image);
template <class... Handles>
void destroyHandles(const Device& device, Handles&... handles) {
  (destroyHandle(device, handles), ...);
}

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
