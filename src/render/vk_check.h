// meihua render: the one check for Vulkan calls that must not fail.
//
// VK_CHECK(call) stops the program (in every build) with the file, line, the call's text
// and the VkResult's name when `call` returns anything but VK_SUCCESS. Use it only where
// a failure is a bug or an exhausted machine; results a call may legally return (no
// device, incomplete lists, out-of-date swapchains) are handled where it is called and
// turned into a Status that travels up to main.
#pragma once

#include <vulkan/vulkan.h>

// Vulkan structs are written `VkFooInfo info{VK_STRUCTURE_TYPE_FOO_INFO};` (the rest
// value-initialised to zero, which is what the spec wants); -Wextra would flag each one.
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"

#include <string>

namespace meihua::render {

// "VK_ERROR_DEVICE_LOST" etc.; "VkResult(n)" for values this build does not know.
const char* vk_result_name(VkResult result);

[[noreturn]] void vk_check_failed(VkResult result, const char* call, const char* file, int line);

// A recoverable failure, returned (never thrown) from device and renderer set-up.
// `no_device` maps to exit code 3 (no Vulkan driver, no suitable device), `failed` to 1.
struct Status {
  // bad_request: the caller asked for something that is not there (e.g. --device 99):
  // a usage error, not a missing device.
  enum Code { ok, no_device, failed, bad_request };
  Code code = ok;
  std::string message;  // one line: what, where, what to do

  static Status success() { return {}; }
  static Status error(Code c, std::string m) { return {c, std::move(m)}; }
  explicit operator bool() const { return code == ok; }
};

}  // namespace meihua::render

#define VK_CHECK(call)                                                                 \
  do {                                                                                 \
    const VkResult vk_check_result_ = (call);                                          \
    if (vk_check_result_ != VK_SUCCESS)                                                \
      ::meihua::render::vk_check_failed(vk_check_result_, #call, __FILE__, __LINE__);  \
  } while (0)
