#include "ui/editor_app.h"
#include "ui/key_taps.h"
#include "ui/panels_routine.h"
#include "ui/sprites.h"

#include "core/exit_codes.h"
#include "render/image_io.h"
#include "render/resources.h"
#include "render/scene_renderer.h"
#include "ui/commands.h"
#include "ui/direct_state.h"
#include "ui/editor_ui.h"
#include "ui/scene_frame.h"
#include "ui/swapchain.h"

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_vulkan.h>

#include <algorithm>
#include <optional>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

namespace meihua::ui {
namespace {

// The process exit code for a renderer failure: 3 no device, 2 a bad request (e.g. a
// --device that names no device), 1 anything else.
int exit_code_of(const render::Status& s) {
  if (s.code == render::Status::no_device) return kExitNoDevice;
  if (s.code == render::Status::bad_request) return kExitUsage;
  return kExitFailure;
}

std::string g_glfw_error;

void glfw_error(int code, const char* text) {
  g_glfw_error = text ? text : ("GLFW error " + std::to_string(code));
}

// Key presses from GLFW's callback (ImGui's backend chains to it), so taps shorter than a
// frame still count (ui/key_taps.h).
KeyTaps g_taps;
void key_callback(GLFWwindow*, int key, int, int action, int mods) { g_taps.push(key, action, mods, glfwGetTime()); }

void check_vk(VkResult r) {
  if (r != VK_SUCCESS) render::vk_check_failed(r, "ImGui Vulkan backend", __FILE__, __LINE__);
}

double now_seconds() {
  using clock = std::chrono::steady_clock;
  return std::chrono::duration<double>(clock::now().time_since_epoch()).count();
}

// The fixed panels draw no background of their own (ImGuiWindowFlags_NoBackground): the
// swapchain image is cleared to this colour instead, which saves lavapipe blending one
// window-sized layer a frame. Popups and modals keep theirs (WindowBg is the same colour).
const ImVec4 kPanelBackground(0.13f, 0.14f, 0.16f, 1.0f);

// The UI is laid out in logical units and drawn `scale` times larger: ImGui sees a
// display of framebuffer / scale with a framebuffer scale of `scale` (the Vulkan backend
// then scales every vertex and clip rectangle), and the font is rasterised at 13 * scale
// pixels and shown at FontGlobalScale 1 / scale, so text stays crisp. The layout, the
// timeline geometry and the window tests' arithmetic stay in logical units.
float monitor_scale(GLFWwindow* window) {
  float x = 1.0f, y = 1.0f;
  glfwGetWindowContentScale(window, &x, &y);
  const float s = std::max(x, y);
  return std::isfinite(s) ? std::clamp(s, 0.5f, 4.0f) : 1.0f;
}

void build_fonts(float scale) {
  ImGuiIO& io = ImGui::GetIO();
  io.Fonts->Clear();
  ImFontConfig font;
  font.SizePixels = std::round(13.0f * scale);
  io.Fonts->AddFontDefault(&font);
  io.FontGlobalScale = 1.0f / scale;
  // Key markers as sprites in the atlas (ui/sprites.h), painted once it is built.
  add_marker_sprites(scale);
  io.Fonts->Build();
  paint_marker_sprites();
}

void style_editor() {
  ImGui::StyleColorsDark();
  ImGuiStyle& s = ImGui::GetStyle();
  s.WindowRounding = 0.0f;
  s.FrameRounding = 3.0f;
  s.GrabRounding = 3.0f;
  s.WindowBorderSize = 1.0f;
  s.FramePadding = ImVec2(6, 3);
  s.ItemSpacing = ImVec2(7, 4);
  ImVec4* c = s.Colors;
  c[ImGuiCol_WindowBg] = kPanelBackground;
  c[ImGuiCol_TitleBg] = ImVec4(0.10f, 0.11f, 0.13f, 1.0f);
  c[ImGuiCol_TitleBgActive] = ImVec4(0.16f, 0.20f, 0.28f, 1.0f);
  c[ImGuiCol_MenuBarBg] = ImVec4(0.10f, 0.11f, 0.13f, 1.0f);
  c[ImGuiCol_FrameBg] = ImVec4(0.20f, 0.22f, 0.26f, 1.0f);
  c[ImGuiCol_Button] = ImVec4(0.24f, 0.27f, 0.33f, 1.0f);
  c[ImGuiCol_ButtonHovered] = ImVec4(0.32f, 0.40f, 0.55f, 1.0f);
  c[ImGuiCol_ButtonActive] = ImVec4(0.40f, 0.50f, 0.70f, 1.0f);
  c[ImGuiCol_SliderGrab] = ImVec4(0.95f, 0.62f, 0.25f, 1.0f);
  c[ImGuiCol_CheckMark] = ImVec4(0.95f, 0.62f, 0.25f, 1.0f);
  c[ImGuiCol_Border] = ImVec4(0.05f, 0.05f, 0.06f, 1.0f);
}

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

  ~Window() {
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

  void make_semaphores() {
    for (VkSemaphore& s : rendered) render::destroyHandle(device, s);
    rendered.clear();
    for (size_t i = 0; i < swapchain.images.size(); ++i) rendered.push_back(render::createSemaphore(device));
  }
};

// Colour images here (swapchain, the renderer's target) have one mip level and one layer.
VkImageMemoryBarrier barrier(VkImage image, VkAccessFlags src, VkAccessFlags dst, VkImageLayout from, VkImageLayout to) {
  return render::imageBarrier(image, src, dst, from, to, VK_IMAGE_ASPECT_COLOR_BIT);
}

void pipeline_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src, VkPipelineStageFlags dst, const VkImageMemoryBarrier& b) {
  vkCmdPipelineBarrier(cmd, src, dst, 0, 0, nullptr, 0, nullptr, 1, &b);
}

// Window tests read these lines to know where to click (see tests/ui/edit_window_test.sh).
void print_geometry(const EditorUi& ui, const EditorModel& model, float ui_scale) {
  static std::string last;
  char line[512];
  const TimelineGeometry& g = ui.timeline;
  std::string text;
  // Window pixels (logical units times the UI scale), as xdotool moves the mouse.
  const float k = ui_scale;
  std::snprintf(line, sizeof line, "geometry timeline keys_x %.3f rows_y %.3f row_h %.3f ruler_y %.3f ruler_h %.3f start %.9f pps %.9f fps %.9g\n",
                g.keys_x * k, g.rows_y * k, TimelineGeometry::kRowHeight * k, g.ruler_y * k, TimelineGeometry::kRulerHeight * k,
                model.view.start, model.view.pixels_per_second * k, model.doc.fps);
  text += line;
  std::snprintf(line, sizeof line, "geometry playhead frame %d time %.9f\n", model.view.frame(), model.view.playhead);
  text += line;
  // Panels and items as laid out this frame (window tests check that nothing is cut off
  // or covered): x0 y0 x1 y1 in window pixels.
  auto rect = [&](const char* name, const Rect& r) {
    std::snprintf(line, sizeof line, "geometry rect %s %.1f %.1f %.1f %.1f\n", name, r.x * k, r.y * k, (r.x + r.w) * k, (r.y + r.h) * k);
    text += line;
  };
  rect("viewport", ui.layout.viewport);
  rect("curves", ui.layout.curves);
  rect("jump", ui.layout.jump);
  rect("timeline", ui.layout.timeline);
  rect("status", ui.layout.status);
  rect("curve_plot", ui.curve_plot);
  rect("insert_button", ui.insert_button);
  rect("readout", ui.readout_rect);
  rect("jump_text", ui.jump_text);
  rect("status_message", ui.status_message);
  rect("status_frame_time", ui.status_frame_time);
  rect("rows_visible", ui.rows_visible);
  rect("all_button", ui.all_button);
  rect("active_point", ui.active_point);
  rect("v0_slider", ui.v0_slider);
  for (const auto& [name, r] : ui.menu_labels) rect(("menu_" + name).c_str(), r);
  std::snprintf(line, sizeof line, "geometry state keys %zu range %.6f %.6f speed %g keys_overlay %d onion %d trails %d\n",
                model.doc.timeline.key_count(), model.view.has_range() ? model.view.range_in : -1.0,
                model.view.has_range() ? model.view.range_out : -1.0, model.view.speed, ui.show_keys ? 1 : 0, ui.onion_skin ? 1 : 0,
                ui.motion_trails ? 1 : 0);
  text += line;
  std::snprintf(line, sizeof line,
                "geometry rhythm bpm %.3f first_beat %.4f audio %d beats %.3f taps %zu snap %s exaggerate %.3f tempo_changes %zu sound %d\n",
                model.doc.tempo ? model.doc.tempo->settings().bpm : 0.0, model.doc.tempo ? model.doc.tempo->settings().first_beat : 0.0,
                ui.audio.loaded() ? 1 : 0, ui.audio.beats ? ui.audio.beats->bpm : 0.0, ui.tap.count(), beat_snap_name(ui.beat_snap),
                static_cast<double>(model.doc.exaggerate), model.doc.tempo ? model.doc.tempo->settings().changes.size() : size_t{0},
                ui.audio.playback && ui.audio.playback->audible() ? 1 : 0);
  text += line;
  text += "geometry status " + (model.status.empty() ? std::string("-") : model.status) + "\n";
  text += direct_geometry(ui, k);
  if (model.selection.active && static_cast<size_t>(model.selection.active->index) < model.doc.timeline.track(model.selection.active->track).keys.size()) {
    const Key& a = model.doc.timeline.track(model.selection.active->track).keys[static_cast<size_t>(model.selection.active->index)];
    std::snprintf(line, sizeof line, "geometry active %d %d t %.6f p %.6f %.6f %.6f\n", static_cast<int>(model.selection.active->track),
                  model.selection.active->index, a.time, a.position.x, a.position.y, a.position.z);
  } else {
    std::snprintf(line, sizeof line, "geometry active none\n");
  }
  text += line;
  std::snprintf(line, sizeof line, "geometry rows_scroll_max %.1f\ngeometry menu %s\ngeometry marker_line %d follow %d\n", ui.rows_scroll_max * k,
                ui.open_menu.empty() ? "-" : ui.open_menu.c_str(), ui.marker_line ? 1 : 0, ui.follow ? 1 : 0);
  text += line;
  for (const auto& s : ui.handle_spots) {
    std::snprintf(line, sizeof line, "geometry handle track %d key %d handle %d x %.3f y %.3f ux %.9g uy %.9g\n", static_cast<int>(s.key.track),
                  s.key.index, s.handle, s.at.x * k, s.at.y * k, s.units.x / k, s.units.y / k);
    text += line;
  }
  if (text == last) return;
  last = text;
  std::fputs(text.c_str(), stdout);
  std::fputs("geometry end\n", stdout);
  std::fflush(stdout);
}

// A start-up step that failed: the exit code and the one-line message.
struct Failure {
  int code = 0;
  std::string message;
};

// Start-up: the window, the Vulkan instance, its surface, the device, the swapchain and
// the per-frame objects (one command buffer, its fence, the acquire semaphore; timestamps
// when benching).
std::optional<Failure> open_window(Window& w, const std::string& title, const EditorOptions& options) {
  glfwSetErrorCallback(glfw_error);
  if (!glfwInit()) {
    return Failure{kExitNoDevice, "edit: no display: " + (g_glfw_error.empty() ? std::string("glfwInit failed") : g_glfw_error) +
                          " (run under X11, or xvfb-run)"};
  }
  if (!glfwVulkanSupported()) return Failure{kExitNoDevice, "edit: no Vulkan loader or driver that can present to a window (install mesa-vulkan-drivers)"};
  glfwWindowHint(GLFW_CLIENT_API, GLFW_NO_API);
  glfwWindowHint(GLFW_SCALE_TO_MONITOR, GLFW_TRUE);
  w.window = glfwCreateWindow(options.width, options.height, title.c_str(), nullptr, nullptr);
  if (!w.window) return Failure{kExitNoDevice, "edit: cannot open a window: " + g_glfw_error};

  uint32_t ext_count = 0;
  const char** exts = glfwGetRequiredInstanceExtensions(&ext_count);
  render::InstanceOptions io_opts;
  io_opts.validate = render::validation_requested_by_env();
  for (uint32_t i = 0; i < ext_count; ++i) io_opts.extensions.emplace_back(exts[i]);
  if (render::Status s = render::createInstance(w.instance, io_opts); !s) return Failure{exit_code_of(s), "edit: " + s.message};
  if (glfwCreateWindowSurface(w.instance.instance, w.window, nullptr, &w.surface) != VK_SUCCESS) {
    return Failure{kExitNoDevice, "edit: cannot create a Vulkan surface for the window: " + g_glfw_error};
  }
  render::DeviceOptions dev_opts;
  dev_opts.surface = w.surface;
  dev_opts.swapchain = true;
  if (render::Status s = render::createDevice(w.device, w.instance, dev_opts); !s) return Failure{exit_code_of(s), "edit: " + s.message};
  const render::Device& device = w.device;

  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(w.window, &fbw, &fbh);
  std::string sc_error;
  const bool vsync = options.bench_frames <= 0;
  if (!createSwapchain(w.swapchain, device, w.surface, static_cast<uint32_t>(fbw), static_cast<uint32_t>(fbh), vsync, &sc_error)) {
    return Failure{kExitNoDevice, "edit: " + sc_error};
  }
  w.make_semaphores();
  w.pool = render::createCommandPool(device, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
  w.cmd = render::allocateCommandBuffer(device, w.pool);
  w.fence = render::createFence(device, VK_FENCE_CREATE_SIGNALED_BIT);
  w.acquired = render::createSemaphore(device);
  if (options.bench_frames > 0) w.timestamps = render::createTimestampPool(device, 4);
  return std::nullopt;
}

// Dear ImGui with its GLFW and Vulkan backends (1.86: the render pass is an argument),
// drawn `scale` times larger (see monitor_scale).
struct ImGuiBackends {
  Window* w = nullptr;
  ImGui_ImplVulkan_InitInfo init{};
  float scale = 1.0f;

  void start(Window& window, float ui_scale) {
    w = &window;
    scale = ui_scale;
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // the layout is fixed; nothing to remember
    style_editor();
    build_fonts(scale);
    glfwSetKeyCallback(w->window, key_callback);  // before the backend, which chains to it
    glfwSetWindowSizeLimits(w->window, static_cast<int>(kMinWindowWidth * scale), static_cast<int>(kMinWindowHeight * scale),
                            GLFW_DONT_CARE, GLFW_DONT_CARE);
    w->imgui_glfw = ImGui_ImplGlfw_InitForVulkan(w->window, true);
    const VkDescriptorPoolSize pool_size{VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, 16};
    VkDescriptorPoolCreateInfo dpi{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    dpi.flags = VK_DESCRIPTOR_POOL_CREATE_FREE_DESCRIPTOR_SET_BIT;
    dpi.maxSets = 16;
    dpi.poolSizeCount = 1;
    dpi.pPoolSizes = &pool_size;
    VK_CHECK(vkCreateDescriptorPool(w->device.device, &dpi, nullptr, &w->imgui_pool));
    init.Instance = w->instance.instance;
    init.PhysicalDevice = w->device.physical;
    init.Device = w->device.device;
    init.QueueFamily = w->device.queue_family;
    init.Queue = w->device.queue;
    init.DescriptorPool = w->imgui_pool;
    init.MSAASamples = VK_SAMPLE_COUNT_1_BIT;
    init.CheckVkResultFn = check_vk;
    start_vulkan();
  }
  // The Vulkan backend with the current fonts uploaded.
  void start_vulkan() {
    init.MinImageCount = w->swapchain.min_image_count;
    init.ImageCount = static_cast<uint32_t>(w->swapchain.images.size());
    w->imgui_vulkan = ImGui_ImplVulkan_Init(&init, w->swapchain.render_pass);
    render::submitAndWait(w->device, w->pool, [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
    ImGui_ImplVulkan_DestroyFontUploadObjects();
  }
  // A new content scale (the window moved to a monitor of another DPI): new fonts. The
  // 1.86 backend cannot replace its font texture, so it is shut down and set up again.
  void rescale(float new_scale) {
    vkDeviceWaitIdle(w->device.device);
    ImGui_ImplVulkan_Shutdown();
    w->imgui_vulkan = false;
    VK_CHECK(vkResetDescriptorPool(w->device.device, w->imgui_pool, 0));
    build_fonts(new_scale);
    start_vulkan();
    scale = new_scale;
  }
  // A new ImGui frame in logical units: the backends set pixels, this divides by the scale.
  void new_frame(const EditorOptions& options) {
    ImGui_ImplVulkan_NewFrame();
    if (options.ui_scale <= 0.0) {
      const float now_scale = monitor_scale(w->window);
      if (std::abs(now_scale - scale) > 1e-3f) rescale(now_scale);
    }
    ImGui_ImplGlfw_NewFrame();
    ImGuiIO& io = ImGui::GetIO();
    io.DisplaySize = ImVec2(io.DisplaySize.x / scale, io.DisplaySize.y / scale);
    io.DisplayFramebufferScale = ImVec2(io.DisplayFramebufferScale.x * scale, io.DisplayFramebufferScale.y * scale);
    if (ImGui::IsMousePosValid(&io.MousePos)) io.MousePos = ImVec2(io.MousePos.x / scale, io.MousePos.y / scale);
  }
};

// Every panel, in drawing order (the modals and the Keys overlay over the rest).
void draw_panels(EditorUi& ui) {
  handle_shortcuts(ui);
  draw_menu_bar(ui);
  draw_viewport(ui);
  draw_timeline(ui);
  draw_curves(ui);
  draw_jump_panel(ui);
  draw_routine_panel(ui);
  draw_stage_panel(ui);
  draw_rhythm_panel(ui);
  draw_status_bar(ui);
  draw_modals(ui);
  draw_keys_overlay(ui);
}

// Where the 3D image goes this frame: the viewport region in framebuffer pixels inside
// the swapchain image, and the size it is rendered at (smaller with --viewport-scale, then
// scaled up by a blit).
struct ViewportRegion {
  int32_t x = 0, y = 0;
  uint32_t w = 1, h = 1;    // in the swapchain image
  uint32_t rw = 1, rh = 1;  // rendered
};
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

// The scene renderer at the region's render size (made on the first frame, resized after),
// and the viewport image the result is blitted into when it is not copied straight in.
// Returns whether the result is copied straight in (swapchain order, scale 1).
std::optional<Failure> prepare_scene_target(Window& w, const ViewportRegion& v, bool* direct) {
  const render::Device& device = w.device;
  if (!w.renderer_made) {
    render::RendererOptions ro;
    ro.width = v.rw;
    ro.height = v.rh;
    // In the swapchain's channel order, so that at scale 1 the result is copied in.
    if (w.swapchain.srgb_twin == VK_FORMAT_B8G8R8A8_SRGB) ro.color_format = VK_FORMAT_B8G8R8A8_SRGB;
    if (render::Status s = render::createSceneRenderer(w.renderer, device, ro); !s) return Failure{exit_code_of(s), "edit: " + s.message};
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
  return std::nullopt;
}

// One frame's commands: the scene, the swapchain image cleared to the panel colour with
// the scene copied into the viewport region, ImGui over it; with `shoot`, the finished
// image copied into the readback buffer. Timestamps (benching) after each part.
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

// Submits the frame (waiting on the acquire, signalling the image's semaphore and the
// fence) and presents it. Returns false when the swapchain must be made again.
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

// After a frame recorded with `shoot`: waits for it and writes the window as a PNG.
bool write_screenshot(Window& w, const std::string& path, std::string* error) {
  VK_CHECK(vkWaitForFences(w.device.device, 1, &w.fence, VK_TRUE, UINT64_MAX));
  const VkExtent2D extent = w.swapchain.extent;
  std::vector<uint8_t> rgba(static_cast<size_t>(extent.width) * extent.height * 4);
  const auto* src = static_cast<const uint8_t*>(w.readback.data);
  const bool bgra = w.swapchain.format == VK_FORMAT_B8G8R8A8_UNORM;
  for (size_t i = 0; i < rgba.size(); i += 4) {
    rgba[i + 0] = src[i + (bgra ? 2 : 0)];
    rgba[i + 1] = src[i + 1];
    rgba[i + 2] = src[i + (bgra ? 0 : 2)];
    rgba[i + 3] = 255;
  }
  const render::Status s = render::write_png(path, extent.width, extent.height, rgba);
  if (!s && error) *error = s.message;
  return static_cast<bool>(s);
}

// Benching: one timed frame's wall time, phases, GPU passes and ImGui geometry.
void record_bench_sample(Window& w, EditorResult& result, double frame_ms, const std::array<double, 6>& phase) {
  result.frame_ms.push_back(frame_ms);
  result.phase_ms.push_back(phase);
  result.ui_geometry.push_back({static_cast<double>(ImGui::GetIO().MetricsRenderVertices), static_cast<double>(ImGui::GetIO().MetricsRenderIndices)});
  if (!w.timestamps) return;
  uint64_t t[4] = {};
  VK_CHECK(vkGetQueryPoolResults(w.device.device, w.timestamps, 0, 4, sizeof(t), t, sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  const double period_ms = w.device.properties.limits.timestampPeriod * 1e-6;
  result.gpu_ms.push_back({static_cast<double>(t[1] - t[0]) * period_ms, static_cast<double>(t[2] - t[1]) * period_ms,
                           static_cast<double>(t[3] - t[2]) * period_ms});
}

}  // namespace

FrameStats frame_stats(std::vector<double> ms) {
  FrameStats s;
  if (ms.empty()) return s;
  std::sort(ms.begin(), ms.end());
  auto at = [&](double q) { return ms[std::min(ms.size() - 1, static_cast<size_t>(std::floor(q * static_cast<double>(ms.size() - 1) + 0.5)))]; };
  s.median = at(0.5);
  s.p95 = at(0.95);
  double sum = 0.0;
  for (double v : ms) sum += v;
  s.mean = sum / static_cast<double>(ms.size());
  return s;
}

EditorResult run_editor(EditorModel& model, const EditorOptions& options) {
  EditorResult result;
  auto fail = [&](int code, std::string message) {
    result.exit_code = code;
    result.message = std::move(message);
    return result;
  };
  if (options.width < 320 || options.height < 240) return fail(kExitUsage, "edit: the window must be at least 320x240");
  if (!(options.viewport_scale > 0.0 && options.viewport_scale <= 1.0)) return fail(kExitUsage, "edit: --viewport-scale must be in (0, 1]");

  // ---- start-up ----
  auto w = std::make_unique<Window>();
  const std::string title = "meihua edit - " + (model.path.empty() ? std::string("demo") : model.path);
  if (const auto f = open_window(*w, title, options)) return fail(f->code, f->message);
  const render::Device& device = w->device;
  const bool vsync = options.bench_frames <= 0;
  ImGuiBackends imgui;
  imgui.start(*w, options.ui_scale > 0.0 ? static_cast<float>(options.ui_scale) : monitor_scale(w->window));

  EditorUi ui;
  ui.model = &model;
  model.autosave_interval = options.autosave_interval;
  if (options.offer_recovery) {
    ui.recover_path = pending_autosave(model);
    ui.ask_recover = !ui.recover_path.empty();
  }

  // ---- frames ----
  bool recreate = false;
  int frame = 0;
  int fbw = 0, fbh = 0;
  std::string sc_error;
  double last = now_seconds();
  const int warmup = 10;
  const bool benching = options.bench_frames > 0;
  if (benching) model.view.playing = true, model.view.loop = true;

  while (true) {
    const double frame_start = now_seconds();
    glfwPollEvents();
    if (glfwWindowShouldClose(w->window)) {
      if (model.dirty() && !ui.quit) {
        glfwSetWindowShouldClose(w->window, GLFW_FALSE);
        ui.ask_close = true;
      } else {
        break;
      }
    }
    glfwGetFramebufferSize(w->window, &fbw, &fbh);
    if (fbw == 0 || fbh == 0) {  // minimised: nothing to draw into
      glfwWaitEventsTimeout(0.1);
      continue;
    }
    if (recreate || static_cast<uint32_t>(fbw) != w->swapchain.extent.width || static_cast<uint32_t>(fbh) != w->swapchain.extent.height) {
      vkDeviceWaitIdle(device.device);
      if (!createSwapchain(w->swapchain, device, w->surface, static_cast<uint32_t>(fbw), static_cast<uint32_t>(fbh), vsync, &sc_error)) {
        glfwWaitEventsTimeout(0.1);
        continue;
      }
      w->make_semaphores();
      ImGui_ImplVulkan_SetMinImageCount(w->swapchain.min_image_count);
      render::destroyHandle(device, w->readback);
      recreate = false;
    }

    const double now = now_seconds();
    const double dt = benching ? 1.0 / model.doc.fps : now - last;
    last = now;
    model.view.advance(dt, model.duration());
    if (!benching) {
      ui.audio.sync(model);
      ui.audio.follow(model, now);
    }
    autosave_tick(model, now);

    imgui.new_frame(options);
    ImGui::NewFrame();
    const ImVec2 display = ImGui::GetIO().DisplaySize;
    ui.layout = compute_layout(display.x, display.y);
    if (frame == 0) frame_all(ui);
    ui.taps = g_taps.take();
    draw_panels(ui);
    ImGui::Render();
    if (ui.quit) break;
    if (options.print_geometry) print_geometry(ui, model, imgui.scale);
    std::array<double, 6> phase{};
    double mark = now_seconds();
    auto lap = [&](int i) {
      const double t = now_seconds();
      phase[static_cast<size_t>(i)] = (t - mark) * 1000.0;
      mark = t;
    };
    phase[0] = (mark - frame_start) * 1000.0;

    // One frame in flight: the renderer's per-frame buffers are written from the host.
    VK_CHECK(vkWaitForFences(device.device, 1, &w->fence, VK_TRUE, UINT64_MAX));
    lap(1);

    const ViewportRegion region = viewport_region(ui.viewport_pixels, w->swapchain.extent, options.viewport_scale);
    bool direct = false;
    if (const auto f = prepare_scene_target(*w, region, &direct)) return fail(f->code, f->message);
    render::SceneFrame scene;
    SceneFrameJob job;
    job.model = &model;
    job.skeleton = &ui.skeleton;
    job.camera = ui.camera;
    job.output = &scene;
    job.pose = &ui.pose;
    job.route_preview = &direct_state().plan_path;
    job.run();
    ui.pose_valid = !scene.joint_model.empty();
    render::updateSceneFrame(w->renderer, device, scene);
    lap(2);

    uint32_t image_index = 0;
    const VkResult acquired = vkAcquireNextImageKHR(device.device, w->swapchain.swapchain, UINT64_MAX, w->acquired, VK_NULL_HANDLE, &image_index);
    if (acquired == VK_ERROR_OUT_OF_DATE_KHR) {
      recreate = true;
      continue;
    }
    if (acquired != VK_SUCCESS && acquired != VK_SUBOPTIMAL_KHR) render::vk_check_failed(acquired, "vkAcquireNextImageKHR", __FILE__, __LINE__);
    lap(3);
    VK_CHECK(vkResetFences(device.device, 1, &w->fence));

    const bool shoot = !options.screenshot.empty() && frame + 1 >= options.after_frames;
    if (shoot && !w->readback.buffer) {
      const VkExtent2D extent = w->swapchain.extent;
      render::createBuffer(w->readback, device, VkDeviceSize{extent.width} * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    }
    VK_CHECK(vkResetCommandBuffer(w->cmd, 0));
    record_frame(*w, w->cmd, image_index, region, direct, shoot);
    lap(4);
    if (!submit_and_present(*w, image_index)) recreate = true;

    if (shoot) {
      std::string error;
      if (!write_screenshot(*w, options.screenshot, &error)) return fail(kExitFailure, "edit: " + error);
      break;
    }
    ++frame;
    if (benching) {
      lap(5);
      if (frame > warmup) record_bench_sample(*w, result, (now_seconds() - frame_start) * 1000.0, phase);
      if (static_cast<int>(result.frame_ms.size()) >= options.bench_frames) break;
    }
  }

  // ---- shut-down (the Window's destructor, in reverse order of creation) ----
  w.reset();
  result.validation_errors = render::validation_counts().errors;
  if (result.validation_errors > 0 && result.exit_code == 0) {
    return fail(kExitFailure, "edit: the Vulkan validation layers reported " + std::to_string(result.validation_errors) + " error(s)");
  }
  return result;
}

}  // namespace meihua::ui
