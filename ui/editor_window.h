// meihua editor: the pieces of the window the main loop (ui/editor_app.cpp) runs, private
// to the editor: the window and its Vulkan objects (ui/editor_window.cpp), Dear ImGui's
// backends (ui/imgui_backends.cpp), one frame's commands (ui/editor_frame.cpp), the
// screenshot (ui/editor_screenshot.cpp), bench sampling (ui/editor_bench.cpp) and the
// window tests' geometry lines (ui/editor_test_hooks.cpp).
#pragma once

#include "render/device.h"
#include "render/resources.h"
#include "render/scene_renderer.h"
#include "ui/editor_app.h"
#include "ui/editor_ui.h"
#include "ui/key_taps.h"
#include "ui/swapchain.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_vulkan.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace meihua::ui {

// The process exit code for a renderer failure: 3 no device, 2 a bad request (e.g. a
// --device that names no device), 1 anything else.
int exit_code_of(const render::Status& s);

// Wall-clock seconds (steady clock).
double now_seconds();

// The fixed panels draw no background of their own (ImGuiWindowFlags_NoBackground): the
// swapchain image is cleared to this colour instead, which saves lavapipe blending one
// window-sized layer a frame. Popups and modals keep theirs (WindowBg is the same colour).
extern const ImVec4 kPanelBackground;

// The UI is laid out in logical units and drawn `scale` times larger: ImGui sees a
// display of framebuffer / scale with a framebuffer scale of `scale` (the Vulkan backend
// then scales every vertex and clip rectangle), and the font is rasterised at 13 * scale
// pixels and shown at FontGlobalScale 1 / scale, so text stays crisp. The layout, the
// timeline geometry and the window tests' arithmetic stay in logical units.
float monitor_scale(GLFWwindow* window);

// The key presses GLFW reported since the last call (ui/key_taps.h).
std::vector<KeyTap> take_key_taps();

// Everything the window owns, destroyed in reverse order of creation.
struct Window {
  GLFWwindow* window = nullptr;
  render::Instance instance;
  VkSurfaceKHR surface = VK_NULL_HANDLE;
  render::Device device;
  Swapchain swapchain;
  VkCommandPool pool = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkFence fence = VK_NULL_HANDLE;
  VkSemaphore acquired = VK_NULL_HANDLE;
  std::vector<VkSemaphore> rendered;  // per swapchain image
  VkDescriptorPool imgui_pool = VK_NULL_HANDLE;
  bool imgui_glfw = false, imgui_vulkan = false;
  render::SceneRenderer renderer;
  bool renderer_made = false;
  render::Image viewport_image;       // the scene in the swapchain's channel order (sRGB)
  render::Buffer readback;            // screenshot pixels
  VkQueryPool timestamps = VK_NULL_HANDLE;  // bench: start, scene drawn, copied, UI drawn

  ~Window();
  // One `rendered` semaphore per swapchain image (after the swapchain is made again).
  void make_semaphores();
};

// Start-up: the window, the Vulkan instance, its surface, the device, the swapchain and
// the per-frame objects (one command buffer, its fence, the acquire semaphore; timestamps
// when benching).
Result open_window(Window& w, const std::string& title, const EditorOptions& options);

// Dear ImGui with its GLFW and Vulkan backends (1.86: the render pass is an argument),
// drawn `scale` times larger (see monitor_scale).
struct ImGuiBackends {
  Window* w = nullptr;
  ImGui_ImplVulkan_InitInfo init{};
  float scale = 1.0f;

  void start(Window& window, float ui_scale);
  // The Vulkan backend with the current fonts uploaded.
  void start_vulkan();
  // A new content scale (the window moved to a monitor of another DPI): new fonts. The
  // 1.86 backend cannot replace its font texture, so it is shut down and set up again.
  void rescale(float new_scale);
  // A new ImGui frame in logical units: the backends set pixels, this divides by the scale.
  void new_frame(const EditorOptions& options);
};

// Every panel, in drawing order (the modals and the Keys overlay over the rest).
void draw_panels(EditorUi& ui);

// Where the 3D image goes this frame: the viewport region in framebuffer pixels inside
// the swapchain image, and the size it is rendered at (smaller with --viewport-scale, then
// scaled up by a blit).
struct ViewportRegion {
  int32_t x = 0, y = 0;
  uint32_t w = 1, h = 1;    // in the swapchain image
  uint32_t rw = 1, rh = 1;  // rendered
};
ViewportRegion viewport_region(const Rect& pixels, VkExtent2D extent, double scale);

// The scene renderer at the region's render size (made on the first frame, resized after),
// and the viewport image the result is blitted into when it is not copied straight in.
// Returns whether the result is copied straight in (swapchain order, scale 1).
Result prepare_scene_target(Window& w, const ViewportRegion& v, bool* direct);

// One frame's commands: the scene, the swapchain image cleared to the panel colour with
// the scene copied into the viewport region, ImGui over it; with `shoot`, the finished
// image copied into the readback buffer. Timestamps (benching) after each part.
void record_frame(Window& w, VkCommandBuffer cmd, uint32_t image_index, const ViewportRegion& v, bool direct, bool shoot);

// Submits the frame (waiting on the acquire, signalling the image's semaphore and the
// fence) and presents it. Returns false when the swapchain must be made again.
bool submit_and_present(Window& w, uint32_t image_index);

// After a frame recorded with `shoot`: waits for it and writes the window as a PNG.
Result write_screenshot(Window& w, const std::string& path);

// Benching: one timed frame's wall time, phases, GPU passes and ImGui geometry.
void record_bench_sample(Window& w, EditorRun& result, double frame_ms, const std::array<double, 6>& phase);

// Window tests read these lines to know where to click (see tests/ui/edit_window_test.sh).
void print_geometry(EditorUi& ui, const EditorModel& model, float ui_scale);

}  // namespace meihua::ui
