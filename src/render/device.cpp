#include "render/device.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace meihua::render {
namespace {

std::atomic<uint64_t> g_errors{0};
std::atomic<uint64_t> g_warnings{0};
std::atomic<bool> g_print{true};
// While vkCreateInstance runs, messages are held back: if it fails (no driver) the
// loader's chatter would bury the one-line error; if it succeeds they are reported.
struct Held {
  bool error;
  std::string text;
};
thread_local std::vector<Held>* t_hold = nullptr;

void report(bool error, const char* text) {
  if (error) {
    ++g_errors;
  } else {
    ++g_warnings;
  }
  if (g_print.load()) std::fprintf(stderr, "vulkan validation %s: %s\n", error ? "error" : "warning", text);
}

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* /*user*/) {
  const bool error = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) != 0;
  const char* text = data && data->pMessage ? data->pMessage : "(no message)";
  if (t_hold) {
    t_hold->push_back({error, text});
  } else {
    report(error, text);
  }
  return VK_FALSE;  // never abort the call: the count decides
}

VkDebugUtilsMessengerCreateInfoEXT messenger_info() {
  VkDebugUtilsMessengerCreateInfoEXT info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  info.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                     VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  info.pfnUserCallback = debug_callback;
  return info;
}

std::string version_string(uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "cpu";
    default: return "other";
  }
}

int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

bool has_extension(VkPhysicalDevice physical, const char* name) {
  uint32_t count = 0;
  if (vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, nullptr) != VK_SUCCESS) return false;
  std::vector<VkExtensionProperties> list(count);
  if (vkEnumerateDeviceExtensionProperties(physical, nullptr, &count, list.data()) < 0) return false;
  for (const auto& e : list) {
    if (std::strcmp(e.extensionName, name) == 0) return true;
  }
  return false;
}

bool dynamic_rendering_supported(VkPhysicalDevice physical, uint32_t api, bool* via_extension) {
  *via_extension = false;
  if (api >= VK_API_VERSION_1_3) {
    VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    f.pNext = &f13;
    vkGetPhysicalDeviceFeatures2(physical, &f);
    return f13.dynamicRendering == VK_TRUE;
  }
  if (has_extension(physical, VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME)) {
    *via_extension = true;
    return true;
  }
  return false;
}

// The first queue family with graphics and compute (and presenting to `surface`), or -1.
int find_queue_family(VkPhysicalDevice physical, VkSurfaceKHR surface) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(physical, &count, families.data());
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & need) != need) continue;
    if (surface != VK_NULL_HANDLE) {
      VkBool32 present = VK_FALSE;
      if (vkGetPhysicalDeviceSurfaceSupportKHR(physical, i, surface, &present) != VK_SUCCESS || !present) continue;
    }
    return static_cast<int>(i);
  }
  return -1;
}

DeviceInfo describe(VkPhysicalDevice physical, uint32_t index, const DeviceOptions* options) {
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(physical, &props);
  VkPhysicalDeviceMemoryProperties memory;
  vkGetPhysicalDeviceMemoryProperties(physical, &memory);
  DeviceInfo info;
  info.index = index;
  info.name = props.deviceName;
  info.type = type_name(props.deviceType);
  info.api_version = props.apiVersion;
  for (uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    if (memory.memoryHeaps[h].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) {
      info.device_local_bytes = std::max<uint64_t>(info.device_local_bytes, memory.memoryHeaps[h].size);
    }
  }
  if (props.apiVersion >= VK_API_VERSION_1_2) {
    VkPhysicalDeviceVulkan12Properties p12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_PROPERTIES};
    VkPhysicalDeviceProperties2 p2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    p2.pNext = &p12;
    vkGetPhysicalDeviceProperties2(physical, &p2);
    info.driver = p12.driverInfo[0] ? p12.driverInfo : p12.driverName;
  }
  bool via_extension = false;
  const VkSurfaceKHR surface = options ? options->surface : VK_NULL_HANDLE;
  if (props.apiVersion < VK_API_VERSION_1_2) {
    info.unsuitable_reason = "Vulkan " + version_string(props.apiVersion) + " < 1.2";
  } else if (!dynamic_rendering_supported(physical, props.apiVersion, &via_extension)) {
    info.unsuitable_reason = "no dynamic rendering";
  } else if (find_queue_family(physical, surface) < 0) {
    info.unsuitable_reason = surface ? "no graphics+compute queue that presents to the window"
                                     : "no graphics+compute queue";
  } else if (options && options->swapchain && !has_extension(physical, VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
    info.unsuitable_reason = "no VK_KHR_swapchain";
  }
  info.suitable = info.unsuitable_reason.empty();
  return info;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  uint32_t count = 0;
  // VK_INCOMPLETE cannot happen with a null array; errors leave the list empty.
  if (vkEnumeratePhysicalDevices(instance, &count, nullptr) != VK_SUCCESS) return {};
  std::vector<VkPhysicalDevice> list(count);
  if (vkEnumeratePhysicalDevices(instance, &count, list.data()) < 0) return {};
  list.resize(count);
  return list;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

const char* vk_result_name(VkResult result) {
  switch (result) {
#define MEIHUA_VK_CASE(x) case x: return #x;
    MEIHUA_VK_CASE(VK_SUCCESS)
    MEIHUA_VK_CASE(VK_NOT_READY)
    MEIHUA_VK_CASE(VK_TIMEOUT)
    MEIHUA_VK_CASE(VK_EVENT_SET)
    MEIHUA_VK_CASE(VK_EVENT_RESET)
    MEIHUA_VK_CASE(VK_INCOMPLETE)
    MEIHUA_VK_CASE(VK_ERROR_OUT_OF_HOST_MEMORY)
    MEIHUA_VK_CASE(VK_ERROR_OUT_OF_DEVICE_MEMORY)
    MEIHUA_VK_CASE(VK_ERROR_INITIALIZATION_FAILED)
    MEIHUA_VK_CASE(VK_ERROR_DEVICE_LOST)
    MEIHUA_VK_CASE(VK_ERROR_MEMORY_MAP_FAILED)
    MEIHUA_VK_CASE(VK_ERROR_LAYER_NOT_PRESENT)
    MEIHUA_VK_CASE(VK_ERROR_EXTENSION_NOT_PRESENT)
    MEIHUA_VK_CASE(VK_ERROR_FEATURE_NOT_PRESENT)
    MEIHUA_VK_CASE(VK_ERROR_INCOMPATIBLE_DRIVER)
    MEIHUA_VK_CASE(VK_ERROR_TOO_MANY_OBJECTS)
    MEIHUA_VK_CASE(VK_ERROR_FORMAT_NOT_SUPPORTED)
    MEIHUA_VK_CASE(VK_ERROR_FRAGMENTED_POOL)
    MEIHUA_VK_CASE(VK_ERROR_UNKNOWN)
    MEIHUA_VK_CASE(VK_ERROR_OUT_OF_POOL_MEMORY)
    MEIHUA_VK_CASE(VK_ERROR_SURFACE_LOST_KHR)
    MEIHUA_VK_CASE(VK_ERROR_NATIVE_WINDOW_IN_USE_KHR)
    MEIHUA_VK_CASE(VK_SUBOPTIMAL_KHR)
    MEIHUA_VK_CASE(VK_ERROR_OUT_OF_DATE_KHR)
#undef MEIHUA_VK_CASE
    default: return "VkResult(unknown)";
  }
}

void vk_check_failed(VkResult result, const char* call, const char* file, int line) {
  std::fprintf(stderr, "%s:%d: Vulkan call failed with %s (%d): %s\n", file, line, vk_result_name(result),
               static_cast<int>(result), call);
  std::fflush(stderr);
  std::abort();
}

ValidationCounts validation_counts() { return {g_errors.load(), g_warnings.load()}; }

bool validation_requested_by_env() {
  const char* v = std::getenv("MEIHUA_VALIDATE");
  return v && *v && std::strcmp(v, "0") != 0;
}

Status createInstance(Instance& result, const InstanceOptions& options) {
  result = {};
  uint32_t loader_version = VK_API_VERSION_1_0;
  if (vkEnumerateInstanceVersion(&loader_version) != VK_SUCCESS || loader_version < VK_API_VERSION_1_2) {
    return Status::error(Status::no_device, "the Vulkan loader is " + version_string(loader_version) +
                                                ", meihua needs 1.2 or newer (install libvulkan1 from a newer release)");
  }
  const bool validate = options.validate || validation_requested_by_env();
  g_print = options.print_messages;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  for (const std::string& e : options.extensions) extensions.push_back(e.c_str());

  uint32_t ext_count = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &ext_count, nullptr);
  std::vector<VkExtensionProperties> available(ext_count);
  vkEnumerateInstanceExtensionProperties(nullptr, &ext_count, available.data());
  auto available_ext = [&](const char* name) {
    return std::any_of(available.begin(), available.end(),
                       [&](const VkExtensionProperties& p) { return std::strcmp(p.extensionName, name) == 0; });
  };
  VkInstanceCreateFlags flags = 0;
  if (available_ext(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
    extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
    flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  }

  if (validate) {
    uint32_t layer_count = 0;
    vkEnumerateInstanceLayerProperties(&layer_count, nullptr);
    std::vector<VkLayerProperties> layer_list(layer_count);
    vkEnumerateInstanceLayerProperties(&layer_count, layer_list.data());
    const bool have = std::any_of(layer_list.begin(), layer_list.end(), [](const VkLayerProperties& p) {
      return std::strcmp(p.layerName, kValidationLayer) == 0;
    });
    if (!have) {
      return Status::error(Status::failed, std::string("validation requested but ") + kValidationLayer +
                                               " is not installed (apt install vulkan-validationlayers, or unset MEIHUA_VALIDATE)");
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "meihua";
  app.applicationVersion = VK_MAKE_API_VERSION(0, 0, 1, 0);
  app.pEngineName = "meihua";
  app.apiVersion = VK_API_VERSION_1_3;

  // Chained so instance creation and destruction (leak reports) are counted too.
  VkDebugUtilsMessengerCreateInfoEXT debug = messenger_info();
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = validate ? &debug : nullptr;
  info.flags = flags;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();

  std::vector<Held> held;
  t_hold = &held;
  const VkResult r = vkCreateInstance(&info, nullptr, &result.instance);
  t_hold = nullptr;
  if (r == VK_SUCCESS) {
    for (const Held& h : held) report(h.error, h.text.c_str());
  }
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED) {
    result = {};
    return Status::error(Status::no_device, std::string("no Vulkan driver found (vkCreateInstance: ") + vk_result_name(r) +
                                                "); install mesa-vulkan-drivers or a GPU driver, check VK_ICD_FILENAMES / VK_DRIVER_FILES");
  }
  if (r == VK_ERROR_EXTENSION_NOT_PRESENT || r == VK_ERROR_LAYER_NOT_PRESENT) {
    result = {};
    return Status::error(Status::failed, std::string("vkCreateInstance: ") + vk_result_name(r) +
                                             " (a required instance extension or layer is missing)");
  }
  VK_CHECK(r);
  result.api_version = loader_version;
  result.validation = validate;
  if (validate) {
    auto create = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(result.instance, "vkCreateDebugUtilsMessengerEXT"));
    if (create) VK_CHECK(create(result.instance, &debug, nullptr, &result.messenger));
  }
  return Status::success();
}

void destroyInstance(Instance& instance) {
  if (instance.instance == VK_NULL_HANDLE) return;
  if (instance.messenger != VK_NULL_HANDLE) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance.instance, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance.instance, instance.messenger, nullptr);
  }
  vkDestroyInstance(instance.instance, nullptr);
  instance = {};
}

std::vector<DeviceInfo> listDevices(const Instance& instance) {
  std::vector<DeviceInfo> out;
  if (instance.instance == VK_NULL_HANDLE) return out;
  const auto list = physical_devices(instance.instance);
  for (uint32_t i = 0; i < list.size(); ++i) out.push_back(describe(list[i], i, nullptr));
  return out;
}

Status createDevice(Device& result, const Instance& instance, const DeviceOptions& options) {
  result = {};
  if (instance.instance == VK_NULL_HANDLE) {
    return Status::error(Status::failed, "createDevice: the instance was not created (call createInstance first)");
  }
  const auto list = physical_devices(instance.instance);
  if (list.empty()) {
    return Status::error(Status::no_device,
                         "no Vulkan device found; install mesa-vulkan-drivers (lavapipe) or a GPU driver");
  }
  std::vector<DeviceInfo> infos;
  for (uint32_t i = 0; i < list.size(); ++i) infos.push_back(describe(list[i], i, &options));

  int chosen = -1;
  if (options.select.empty()) {
    int best_rank = -1;
    for (const DeviceInfo& d : infos) {
      VkPhysicalDeviceProperties props;
      vkGetPhysicalDeviceProperties(list[d.index], &props);
      if (d.suitable && type_rank(props.deviceType) > best_rank) {
        best_rank = type_rank(props.deviceType);
        chosen = static_cast<int>(d.index);
      }
    }
    if (chosen < 0) {
      std::string why;
      for (const DeviceInfo& d : infos) why += (why.empty() ? "" : "; ") + d.name + ": " + d.unsuitable_reason;
      return Status::error(Status::no_device, "no suitable Vulkan device (" + why + ")");
    }
  } else {
    const std::string& s = options.select;
    const bool numeric = std::all_of(s.begin(), s.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); });
    if (numeric) {
      const unsigned long n = std::strtoul(s.c_str(), nullptr, 10);
      if (n >= infos.size()) {
        return Status::error(Status::bad_request, "--device " + s + ": there are only " + std::to_string(infos.size()) +
                                                    " Vulkan devices (see meihua devices)");
      }
      chosen = static_cast<int>(n);
    } else {
      for (const DeviceInfo& d : infos) {
        if (lower(d.name).find(lower(s)) != std::string::npos) {
          chosen = static_cast<int>(d.index);
          break;
        }
      }
      if (chosen < 0) {
        return Status::error(Status::bad_request, "--device '" + s + "': no Vulkan device has that in its name (see meihua devices)");
      }
    }
    if (!infos[static_cast<size_t>(chosen)].suitable) {
      const DeviceInfo& d = infos[static_cast<size_t>(chosen)];
      return Status::error(Status::no_device, "Vulkan device " + std::to_string(d.index) + " (" + d.name +
                                                  ") cannot be used: " + d.unsuitable_reason);
    }
  }

  VkPhysicalDevice physical = list[static_cast<size_t>(chosen)];
  result.physical = physical;
  result.info = infos[static_cast<size_t>(chosen)];
  vkGetPhysicalDeviceProperties(physical, &result.properties);
  vkGetPhysicalDeviceMemoryProperties(physical, &result.memory);
  result.queue_family = static_cast<uint32_t>(find_queue_family(physical, options.surface));
  result.is_cpu = result.properties.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU;
  result.color_depth_samples = result.properties.limits.framebufferColorSampleCounts &
                               result.properties.limits.framebufferDepthSampleCounts;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = result.queue_family;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;

  std::vector<const char*> extensions;
  bool via_extension = false;
  dynamic_rendering_supported(physical, result.properties.apiVersion, &via_extension);
  if (via_extension) extensions.push_back(VK_KHR_DYNAMIC_RENDERING_EXTENSION_NAME);
  if (options.swapchain) extensions.push_back(VK_KHR_SWAPCHAIN_EXTENSION_NAME);

  VkPhysicalDeviceFeatures supported{};
  vkGetPhysicalDeviceFeatures(physical, &supported);
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
  features.features.fillModeNonSolid = supported.fillModeNonSolid;
  features.features.wideLines = supported.wideLines;
  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceDynamicRenderingFeaturesKHR dynamic{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DYNAMIC_RENDERING_FEATURES_KHR};
  if (via_extension) {
    dynamic.dynamicRendering = VK_TRUE;
    features.pNext = &dynamic;
  } else {
    f13.dynamicRendering = VK_TRUE;
    features.pNext = &f13;
  }

  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.pNext = &features;
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  info.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();
  const VkResult r = vkCreateDevice(physical, &info, nullptr, &result.device);
  if (r == VK_ERROR_INITIALIZATION_FAILED || r == VK_ERROR_DEVICE_LOST || r == VK_ERROR_EXTENSION_NOT_PRESENT ||
      r == VK_ERROR_FEATURE_NOT_PRESENT) {
    const std::string name = result.info.name;
    result = {};
    return Status::error(Status::no_device, "cannot open Vulkan device '" + name + "' (vkCreateDevice: " + vk_result_name(r) + ")");
  }
  VK_CHECK(r);
  vkGetDeviceQueue(result.device, result.queue_family, 0, &result.queue);

  const char* suffix = via_extension ? "KHR" : "";
  result.commands.begin_rendering = reinterpret_cast<PFN_vkCmdBeginRendering>(
      vkGetDeviceProcAddr(result.device, (std::string("vkCmdBeginRendering") + suffix).c_str()));
  result.commands.end_rendering = reinterpret_cast<PFN_vkCmdEndRendering>(
      vkGetDeviceProcAddr(result.device, (std::string("vkCmdEndRendering") + suffix).c_str()));
  if (!result.commands.begin_rendering || !result.commands.end_rendering) {
    destroyDevice(result);
    return Status::error(Status::no_device, "the Vulkan device has no vkCmdBeginRendering (dynamic rendering)");
  }
  return Status::success();
}

void destroyDevice(Device& device) {
  if (device.device != VK_NULL_HANDLE) {
    vkDeviceWaitIdle(device.device);
    vkDestroyDevice(device.device, nullptr);
  }
  device = {};
}

}  // namespace meihua::render
