// meihua render: Vulkan instance, validation, physical-device choice and the logical
// device with its one queue.
//
// Two steps, so a windowed caller can make a surface in between:
//   Instance instance;  Status s = createInstance(instance, {...});
//   (optional) glfwCreateWindowSurface(instance.instance, window, nullptr, &surface);
//   Device device;      s = createDevice(device, instance, {.surface = surface, .swapchain = true});
//   ...
//   destroyDevice(device);  (destroy the surface)  destroyInstance(instance);
// Every create returns a Status: no loader, no driver or no suitable device give
// Status::no_device (exit code 3), never an abort. After a failed create the handle
// struct is left empty and destroying it is a no-op.
#pragma once

#include "render/vk_check.h"

#include <cstdint>
#include <string>
#include <vector>

namespace meihua::render {

// Messages the validation layers sent through the debug messenger, summed over every
// instance of the process (so tests can check them after shutdown, leaks included).
struct ValidationCounts {
  uint64_t errors = 0;
  uint64_t warnings = 0;
};
ValidationCounts validation_counts();

// True when env MEIHUA_VALIDATE is set to something other than "" or "0".
bool validation_requested_by_env();

struct InstanceOptions {
  bool validate = false;  // enable VK_LAYER_KHRONOS_validation + messenger (also when env MEIHUA_VALIDATE=1)
  bool print_messages = true;  // print each validation warning/error to stderr
  // Extra instance extensions, e.g. glfwGetRequiredInstanceExtensions() for a window.
  std::vector<std::string> extensions;
};

struct Instance {
  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
  bool validation = false;  // the layers are active
  uint32_t api_version = 0; // of the loader
};

Status createInstance(Instance& result, const InstanceOptions& options = {});
void destroyInstance(Instance& instance);

// One physical device as `meihua devices` lists it.
struct DeviceInfo {
  uint32_t index = 0;         // position in vkEnumeratePhysicalDevices
  std::string name;           // deviceName
  std::string type;           // "discrete", "integrated", "virtual", "cpu", "other"
  uint32_t api_version = 0;
  std::string driver;         // driverInfo, e.g. "Mesa 22.3.6 (LLVM 15.0.6)"
  uint64_t device_local_bytes = 0;  // largest DEVICE_LOCAL heap
  bool suitable = false;      // has what meihua needs (see unsuitable_reason)
  std::string unsuitable_reason;  // empty when suitable
};
std::vector<DeviceInfo> listDevices(const Instance& instance);

struct DeviceOptions {
  // "" picks the best suitable device: discrete > integrated > virtual > CPU (lavapipe).
  // A number selects that index of listDevices(); anything else the first device whose
  // name contains it (case-insensitive).
  std::string select;
  bool swapchain = false;               // enable VK_KHR_swapchain (needs the instance's surface extensions)
  VkSurfaceKHR surface = VK_NULL_HANDLE;  // if set, the queue family must present to it
};

// Pointers to commands that are core in 1.3 but extensions in 1.2 (dynamic rendering).
struct DeviceCommands {
  PFN_vkCmdBeginRendering begin_rendering = nullptr;
  PFN_vkCmdEndRendering end_rendering = nullptr;
};

struct Device {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  uint32_t queue_family = 0;  // graphics + compute (+ present when a surface was given)
  VkQueue queue = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties{};
  VkPhysicalDeviceMemoryProperties memory{};
  DeviceInfo info;
  DeviceCommands commands;
  bool is_cpu = false;        // lavapipe/SwiftShader: keep MSAA off and shadow maps small
  VkSampleCountFlags color_depth_samples = VK_SAMPLE_COUNT_1_BIT;  // supported by both
};

Status createDevice(Device& result, const Instance& instance, const DeviceOptions& options = {});
void destroyDevice(Device& device);

}  // namespace meihua::render
