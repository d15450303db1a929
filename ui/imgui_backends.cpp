// Dear ImGui on the editor's window: its GLFW and Vulkan backends, the fonts at the UI's
// scale (with the marker sprites in the atlas), the editor's style, and the key presses
// the GLFW callback collects between frames.
#include "ui/editor_window.h"

#include "ui/sprites.h"

#include <imgui_impl_glfw.h>

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {

// Key presses from GLFW's callback (ImGui's backend chains to it), so taps shorter than a
// frame still count (ui/key_taps.h).
KeyTaps g_taps;
void key_callback(GLFWwindow*, int key, int, int action, int mods) { g_taps.push(key, action, mods, glfwGetTime()); }

void check_vk(VkResult r) {
  if (r != VK_SUCCESS) render::vk_check_failed(r, "ImGui Vulkan backend", __FILE__, __LINE__);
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

}  // namespace

const ImVec4 kPanelBackground(0.13f, 0.14f, 0.16f, 1.0f);

float monitor_scale(GLFWwindow* window) {
  float x = 1.0f, y = 1.0f;
  glfwGetWindowContentScale(window, &x, &y);
  const float s = std::max(x, y);
  return std::isfinite(s) ? std::clamp(s, 0.5f, 4.0f) : 1.0f;
}

std::vector<KeyTap> take_key_taps() { return g_taps.take(); }

void ImGuiBackends::start(Window& window, float ui_scale) {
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

void ImGuiBackends::start_vulkan() {
  init.MinImageCount = w->swapchain.min_image_count;
  init.ImageCount = static_cast<uint32_t>(w->swapchain.images.size());
  w->imgui_vulkan = ImGui_ImplVulkan_Init(&init, w->swapchain.render_pass);
  render::submitAndWait(w->device, w->pool, [](VkCommandBuffer cmd) { ImGui_ImplVulkan_CreateFontsTexture(cmd); });
  ImGui_ImplVulkan_DestroyFontUploadObjects();
}

void ImGuiBackends::rescale(float new_scale) {
  vkDeviceWaitIdle(w->device.device);
  ImGui_ImplVulkan_Shutdown();
  w->imgui_vulkan = false;
  VK_CHECK(vkResetDescriptorPool(w->device.device, w->imgui_pool, 0));
  build_fonts(new_scale);
  start_vulkan();
  scale = new_scale;
}

void ImGuiBackends::new_frame(const EditorOptions& options) {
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

}  // namespace meihua::ui
