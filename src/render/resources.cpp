#include "render/resources.h"

#include <cstring>

namespace meihua::render {

uint32_t selectMemoryType(const VkPhysicalDeviceMemoryProperties& memory, uint32_t type_bits, VkMemoryPropertyFlags flags) {
  for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    if ((type_bits & (1u << i)) && (memory.memoryTypes[i].propertyFlags & flags) == flags) return i;
  }
  return ~0u;
}

void createBuffer(Buffer& result, const Device& device, VkDeviceSize size, VkBufferUsageFlags usage,
                  VkMemoryPropertyFlags memory_flags) {
  result = {};
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = size;
  info.usage = usage;
  VK_CHECK(vkCreateBuffer(device.device, &info, nullptr, &result.buffer));
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(device.device, result.buffer, &req);

  if (memory_flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) memory_flags |= VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
  uint32_t type = ~0u;
  if (memory_flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) {
    type = selectMemoryType(device.memory, req.memoryTypeBits,
                            memory_flags | VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
  }
  if (type == ~0u) type = selectMemoryType(device.memory, req.memoryTypeBits, memory_flags);
  if (type == ~0u) VK_CHECK(VK_ERROR_OUT_OF_DEVICE_MEMORY);  // no memory type with these flags

  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = type;
  VK_CHECK(vkAllocateMemory(device.device, &alloc, nullptr, &result.memory));
  VK_CHECK(vkBindBufferMemory(device.device, result.buffer, result.memory, 0));
  if (device.memory.memoryTypes[type].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) {
    VK_CHECK(vkMapMemory(device.device, result.memory, 0, size, 0, &result.data));
  }
  result.size = size;
}

void destroyBuffer(Buffer& buffer, const Device& device) {
  if (buffer.buffer) vkDestroyBuffer(device.device, buffer.buffer, nullptr);
  if (buffer.memory) vkFreeMemory(device.device, buffer.memory, nullptr);  // unmaps
  buffer = {};
}

void createImage(Image& result, const Device& device, uint32_t width, uint32_t height, VkFormat format,
                 VkImageUsageFlags usage, VkSampleCountFlagBits samples) {
  result = {};
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = samples;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = usage;
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(device.device, &info, nullptr, &result.image));

  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(device.device, result.image, &req);
  uint32_t type = selectMemoryType(device.memory, req.memoryTypeBits, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  if (type == ~0u) type = selectMemoryType(device.memory, req.memoryTypeBits, 0);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = type;
  VK_CHECK(vkAllocateMemory(device.device, &alloc, nullptr, &result.memory));
  VK_CHECK(vkBindImageMemory(device.device, result.image, result.memory, 0));

  const bool depth = format == VK_FORMAT_D32_SFLOAT || format == VK_FORMAT_D16_UNORM ||
                     format == VK_FORMAT_D24_UNORM_S8_UINT || format == VK_FORMAT_D32_SFLOAT_S8_UINT;
  result.aspect = depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT;
  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = result.image;
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = format;
  view.subresourceRange = {result.aspect, 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(device.device, &view, nullptr, &result.view));
  result.format = format;
  result.width = width;
  result.height = height;
  result.samples = samples;
}

void destroyImage(Image& image, const Device& device) {
  if (image.view) vkDestroyImageView(device.device, image.view, nullptr);
  if (image.image) vkDestroyImage(device.device, image.image, nullptr);
  if (image.memory) vkFreeMemory(device.device, image.memory, nullptr);
  image = {};
}

VkShaderModule createShaderModule(const Device& device, std::span<const uint32_t> spirv) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size_bytes();
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(device.device, &info, nullptr, &module));
  return module;
}

void createSingleDescriptorSet(const Device& device, VkDescriptorSetLayout layout,
                               std::span<const VkDescriptorPoolSize> sizes, VkDescriptorPool& pool, VkDescriptorSet& set) {
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = static_cast<uint32_t>(sizes.size());
  pool_info.pPoolSizes = sizes.data();
  VK_CHECK(vkCreateDescriptorPool(device.device, &pool_info, nullptr, &pool));
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  VK_CHECK(vkAllocateDescriptorSets(device.device, &alloc, &set));
}

void createLayouts(const Device& device, std::span<const VkDescriptorSetLayoutBinding> bindings, VkPushConstantRange push,
                   VkDescriptorSetLayout& set_layout, VkPipelineLayout& pipeline_layout) {
  VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  set_info.bindingCount = static_cast<uint32_t>(bindings.size());
  set_info.pBindings = bindings.data();
  VK_CHECK(vkCreateDescriptorSetLayout(device.device, &set_info, nullptr, &set_layout));
  VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layout_info.setLayoutCount = 1;
  layout_info.pSetLayouts = &set_layout;
  layout_info.pushConstantRangeCount = 1;
  layout_info.pPushConstantRanges = &push;
  VK_CHECK(vkCreatePipelineLayout(device.device, &layout_info, nullptr, &pipeline_layout));
}

VkCommandPool createCommandPool(const Device& device, VkCommandPoolCreateFlags flags) {
  VkCommandPoolCreateInfo info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  info.flags = flags;
  info.queueFamilyIndex = device.queue_family;
  VkCommandPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateCommandPool(device.device, &info, nullptr, &pool));
  return pool;
}

VkCommandBuffer allocateCommandBuffer(const Device& device, VkCommandPool pool) {
  VkCommandBufferAllocateInfo alloc{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  alloc.commandPool = pool;
  alloc.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  alloc.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(device.device, &alloc, &cmd));
  return cmd;
}

VkFence createFence(const Device& device, VkFenceCreateFlags flags) {
  VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  info.flags = flags;
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(device.device, &info, nullptr, &fence));
  return fence;
}

VkSemaphore createSemaphore(const Device& device) {
  VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore semaphore = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSemaphore(device.device, &info, nullptr, &semaphore));
  return semaphore;
}

VkQueryPool createTimestampPool(const Device& device, uint32_t count) {
  if (!device.properties.limits.timestampComputeAndGraphics) return VK_NULL_HANDLE;
  VkQueryPoolCreateInfo info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  info.queryType = VK_QUERY_TYPE_TIMESTAMP;
  info.queryCount = count;
  VkQueryPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateQueryPool(device.device, &info, nullptr, &pool));
  return pool;
}

// One body for every handle type: vkDestroyX(device, handle, nullptr) when not null.
template <class Handle, class Destroy>
static void destroyWith(const Device& device, Handle& handle, Destroy destroy) {
  if (handle) destroy(device.device, handle, nullptr);
  handle = VK_NULL_HANDLE;
}

void destroyHandle(const Device& device, VkPipeline& handle) { destroyWith(device, handle, vkDestroyPipeline); }
void destroyHandle(const Device& device, VkPipelineLayout& handle) { destroyWith(device, handle, vkDestroyPipelineLayout); }
void destroyHandle(const Device& device, VkDescriptorSetLayout& handle) {
  destroyWith(device, handle, vkDestroyDescriptorSetLayout);
}
void destroyHandle(const Device& device, VkDescriptorPool& handle) { destroyWith(device, handle, vkDestroyDescriptorPool); }
void destroyHandle(const Device& device, VkBufferView& handle) { destroyWith(device, handle, vkDestroyBufferView); }
void destroyHandle(const Device& device, VkSampler& handle) { destroyWith(device, handle, vkDestroySampler); }
void destroyHandle(const Device& device, VkCommandPool& handle) { destroyWith(device, handle, vkDestroyCommandPool); }
void destroyHandle(const Device& device, VkFence& handle) { destroyWith(device, handle, vkDestroyFence); }
void destroyHandle(const Device& device, VkSemaphore& handle) { destroyWith(device, handle, vkDestroySemaphore); }
void destroyHandle(const Device& device, VkQueryPool& handle) { destroyWith(device, handle, vkDestroyQueryPool); }
void destroyHandle(const Device& device, VkShaderModule& handle) { destroyWith(device, handle, vkDestroyShaderModule); }
void destroyHandle(const Device& device, Buffer& buffer) { destroyBuffer(buffer, device); }
void destroyHandle(const Device& device, Image& image) { destroyImage(image, device); }

void submitAndWait(const Device& device, VkCommandPool pool, const std::function<void(VkCommandBuffer)>& record) {
  VkCommandBuffer cmd = allocateCommandBuffer(device, pool);
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));
  record(cmd);
  VK_CHECK(vkEndCommandBuffer(cmd));

  VkFence fence = createFence(device);
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(device.queue, 1, &submit, fence));
  VK_CHECK(vkWaitForFences(device.device, 1, &fence, VK_TRUE, UINT64_MAX));
  destroyHandle(device, fence);
  vkFreeCommandBuffers(device.device, pool, 1, &cmd);
}

void uploadBuffer(const Device& device, VkCommandPool pool, const Buffer& dst, const void* data, size_t bytes,
                  VkDeviceSize offset) {
  if (bytes == 0) return;
  if (dst.data) {
    std::memcpy(static_cast<char*>(dst.data) + offset, data, bytes);
    return;
  }
  Buffer staging;
  createBuffer(staging, device, bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT);
  std::memcpy(staging.data, data, bytes);
  submitAndWait(device, pool, [&](VkCommandBuffer cmd) {
    VkBufferCopy region{0, offset, bytes};
    vkCmdCopyBuffer(cmd, staging.buffer, dst.buffer, 1, &region);
  });
  destroyBuffer(staging, device);
}

// Both barriers leave queue ownership alone and cover the whole resource.
VkImageMemoryBarrier imageBarrier(VkImage image, VkAccessFlags src_access, VkAccessFlags dst_access,
                                  VkImageLayout old_layout, VkImageLayout new_layout, VkImageAspectFlags aspect) {
  return {VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER, nullptr, src_access, dst_access, old_layout, new_layout,
          VK_QUEUE_FAMILY_IGNORED, VK_QUEUE_FAMILY_IGNORED, image,
          VkImageSubresourceRange{aspect, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS}};
}

VkBufferMemoryBarrier bufferBarrier(VkBuffer buffer, VkAccessFlags src_access, VkAccessFlags dst_access) {
  return {VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER, nullptr, src_access, dst_access, VK_QUEUE_FAMILY_IGNORED,
          VK_QUEUE_FAMILY_IGNORED, buffer, 0, VK_WHOLE_SIZE};
}

}  // namespace meihua::render
