// The editor's window: GLFW, the Vulkan instance, surface, device and swapchain, and the
// per-frame objects; torn down in reverse order of creation.
#include "ui/editor_window.h"

#include "core/exit_codes.h"

#include <imgui_impl_glfw.h>

#include <chrono>

namespace meihua::ui {
namespace {

std::string g_glfw_error;

void glfw_error(int code, const char* text) {
  g_glfw_error = text ? text : ("GLFW error " + std::to_string(code));
}

}  // namespace

// The process exit code for a renderer failure: 3 no device, 2 a bad request (e.g. a
// --device that names no device), 1 anything else.
int exit_code_of(const render::Status& s) {
  if (s.code == render::Status::no_device) return kExitNoDevice;
  if (s.code == render::Status::bad_request) return kExitUsage;
  return kExitFailure;
}

double now_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

Window::~Window() {
  if (device.device) vkDeviceWaitIdle(device.device);
  if (imgui_vulkan) ImGui_ImplVulkan_Shutdown();
  if (imgui_glfw) ImGui_ImplGlfw_Shutdown();
  if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  if (device.device) {
    render::destroyHandles(device, readback, viewport_image);
    if (renderer_made) render::destroySceneRenderer(renderer, device);
    render::destroyHandle(device, imgui_pool);
    for (VkSemaphore& s : rendered) render::destroyHandle(device, s);
    render::destroyHandles(device, acquired, fence, timestamps, pool);
    destroySwapchain(swapchain, device, true);
    render::destroyDevice(device);
  }
  if (surface) vkDestroySurfaceKHR(instance.instance, surface, nullptr);
  render::destroyInstance(instance);
  if (window) glfwDestroyWindow(window);
  glfwTerminate();
}

void Window::make_semaphores() {
  for (VkSemaphore& s : rendered) render::destroyHandle(device, s);
  rendered.clear();
  for (size_t i = 0; i < swapchain.images.size(); ++i) rendered.push_back(render::createSemaphore(device));
}

// Start-up: the window, the Vulkan instance, its surface, the device, the swapchain and
// the per-frame objects (one command buffer, its fence, the acquire semaphore; timestamps
// when benching).
Result open_window(Window& w, const std::string& title, const EditorOptions& options) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    return failure(kExitNoDevice, "edit: no display: " + (g_glfw_error.empty() ? std::string("glfwInit failed") : g_glfw_error) +
                          " (run under X11, or xvfb-run)");
  }
  if (!glfwVulkanSupported()) return failure(kExitNoDevice, "edit: no Vulkan loader or driver that can present to a window (install mesa-vulkan-drivers)");
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  w.window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!w.window) return failure(kExitNoDevice, "edit: cannot open a window: " + g_glfw_error);

  uint32_t ext_count = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&ext_count);
  render::InstanceOptions io_opts;
  io_opts.validate = render::validation_requested_by_env();
  for (uint32_t i = 0; i < ext_count; ++i) io_opts.extensions.emplace_back(exts[i]);
  if (render::Status s = render::createInstance(w.instance, io_opts); !s) return failure(exit_code_of(s), "edit: " + s.message);
  if (glfwCreateWindowSurface(w.instance.instance, w.window, nullptr, &w.surface) != VK_SUCCESS) {
    return failure(kExitNoDevice, "edit: cannot create a Vulkan surface for the window: " + g_glfw_error);
  }
  render::DeviceOptions dev_opts;
  dev_opts.surface = w.surface;
  dev_opts.swapchain = true;
  if (render::Status s = render::createDevice(w.device, w.instance, dev_opts); !s) return failure(exit_code_of(s), "edit: " + s.message);
  const render::Device& device = w.device;

  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(w.window, &fbw, &fbh);
  const bool vsync = options.bench_frames <= 0;
  if (Result r = createSwapchain(w.swapchain, device, w.surface, static_cast<uint32_t>(fbw), static_cast<uint32_t>(fbh), vsync); !r) {
    return failure(r.failure_code, "edit: " + r.error);
  }
  w.make_semaphores();
  w.pool = render::createCommandPool(device, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
  w.cmd = render::allocateCommandBuffer(device, w.pool);
  w.fence = render::createFence(device, VK_FENCE_CREATE_SIGNALED_BIT);
  w.acquired = render::createSemaphore(device);
  if (options.bench_frames > 0) w.timestamps = render::createTimestampPool(device, 4);
  return {};
}

}  // namespace meihua::ui
