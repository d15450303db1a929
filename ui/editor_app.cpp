// The editor's main loop: start-up, one frame after another (events, the UI, the scene,
// the frame's commands, present), the screenshot or the bench frames, shut-down.
#include "ui/editor_window.h"

#include "core/exit_codes.h"
#include "ui/commands.h"
#include "ui/direct_state.h"
#include "ui/panels_routine.h"
#include "ui/scene_frame.h"

#include <imgui_impl_vulkan.h>

#include <memory>

namespace meihua::ui {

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

namespace {

// What the window allows this pass of the loop.
enum class WindowStep {
  draw,  // draw a frame
  wait,  // nothing to draw into yet (minimised, or the swapchain could not be made): poll again
  quit,  // the window closed (no unsaved edits, or the user answered)
};

// The window's events: a close request (with unsaved edits it asks first), a minimised
// window, a resized or out-of-date swapchain (made again at the framebuffer's size).
WindowStep prepare_window(Window& w, EditorUi& ui, const EditorModel& model, bool vsync, bool& recreate) {
  glfwPollEvents();
  if (glfwWindowShouldClose(w.window)) {
    if (model.dirty() && !ui.quit) {
      glfwSetWindowShouldClose(w.window, GLFW_FALSE);
      ui.ask_close = true;
    } else {
      return WindowStep::quit;
    }
  }
  int fbw = 0, fbh = 0;
  glfwGetFramebufferSize(w.window, &fbw, &fbh);
  if (fbw == 0 || fbh == 0) {  // minimised: nothing to draw into
    glfwWaitEventsTimeout(0.1);
    return WindowStep::wait;
  }
  if (recreate || static_cast<uint32_t>(fbw) != w.swapchain.extent.width || static_cast<uint32_t>(fbh) != w.swapchain.extent.height) {
    vkDeviceWaitIdle(w.device.device);
    if (!createSwapchain(w.swapchain, w.device, w.surface, static_cast<uint32_t>(fbw), static_cast<uint32_t>(fbh), vsync)) {
      glfwWaitEventsTimeout(0.1);
      return WindowStep::wait;
    }
    w.make_semaphores();
    ImGui_ImplVulkan_SetMinImageCount(w.swapchain.min_image_count);
    render::destroyHandle(w.device, w.readback);
    recreate = false;
  }
  return WindowStep::draw;
}

// The document's clock for this frame: the playhead (a fixed step when benching), the
// drum following it, the autosave.
void advance_clock(EditorUi& ui, EditorModel& model, bool benching, double& last) {
  const double now = now_seconds();
  const double dt = benching ? 1.0 / model.doc.fps : now - last;
  last = now;
  model.view.advance(dt, model.duration());
  if (!benching) {
    ui.audio.sync(model);
    ui.audio.follow(model, now);
  }
  autosave_tick(model, now);
}

// This frame's UI: the layout at the window's size, the key presses since the last frame,
// every panel; ImGui's draw data is ready afterwards.
void build_ui(ImGuiBackends& imgui, EditorUi& ui, const EditorOptions& options, int frame) {
  imgui.new_frame(options);
  ImGui::NewFrame();
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ui.layout = compute_layout(display.x, display.y);
  if (frame == 0) frame_all(ui);
  ui.taps = take_key_taps();
  draw_panels(ui);
  ImGui::Render();
}

// The pose at the playhead and the scene around it (stage, route preview), into the
// renderer's per-frame buffers.
void update_scene(Window& w, EditorUi& ui, EditorModel& model) {
  render::SceneFrame scene;
  SceneFrameJob job;
  job.model = &model;
  job.skeleton = &ui.skeleton;
  job.camera = ui.camera;
  job.output = &scene;
  job.pose = &ui.pose;
  job.route_preview = &ui.panels.direct.plan_path;
  job.run();
  ui.pose_valid = !scene.joint_model.empty();
  render::updateSceneFrame(w.renderer, w.device, scene);
}

// The next swapchain image, or nullopt when the swapchain is out of date (make it again).
std::optional<uint32_t> acquire_image(Window& w) {
  uint32_t image_index = 0;
  const VkResult acquired = vkAcquireNextImageKHR(w.device.device, w.swapchain.swapchain, UINT64_MAX, w.acquired, VK_NULL_HANDLE, &image_index);
  if (acquired == VK_ERROR_OUT_OF_DATE_KHR) return std::nullopt;
  if (acquired != VK_SUCCESS && acquired != VK_SUBOPTIMAL_KHR) render::vk_check_failed(acquired, "vkAcquireNextImageKHR", __FILE__, __LINE__);
  return image_index;
}

// Bench: the ms of each phase of one frame (see EditorRun::phase_ms).
struct PhaseClock {
  std::array<double, 6> phase{};
  double mark = now_seconds();
  void lap(int i) {
    const double t = now_seconds();
    phase[static_cast<size_t>(i)] = (t - mark) * 1000.0;
    mark = t;
  }
};

}  // namespace

EditorRun run_editor(EditorModel& model, const EditorOptions& options) {
  EditorRun result;
  auto fail = [&](Result status) {
    result.status = std::move(status);
    return result;
  };
  if (options.width < 320 || options.height < 240) return fail(failure(kExitUsage, "edit: the window must be at least 320x240"));
  if (!(options.viewport_scale > 0.0 && options.viewport_scale <= 1.0)) return fail(failure(kExitUsage, "edit: --viewport-scale must be in (0, 1]"));

  // ---- start-up ----
  auto w = std::make_unique<Window>();
  const std::string title = "meihua edit - " + (model.path.empty() ? std::string("demo") : model.path);
  if (Result r = open_window(*w, title, options); !r) return fail(std::move(r));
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
  double last = now_seconds();
  const int warmup = 10;
  const bool benching = options.bench_frames > 0;
  if (benching) model.view.playing = true, model.view.loop = true;

  while (true) {
    const double frame_start = now_seconds();
    const WindowStep step = prepare_window(*w, ui, model, vsync, recreate);
    if (step == WindowStep::quit) break;
    if (step == WindowStep::wait) continue;
    advance_clock(ui, model, benching, last);
    build_ui(imgui, ui, options, frame);
    if (ui.quit) break;
    if (options.print_geometry) print_geometry(ui, model, imgui.scale);
    PhaseClock clock;
    clock.phase[0] = (clock.mark - frame_start) * 1000.0;

    // One frame in flight: the renderer's per-frame buffers are written from the host.
    VK_CHECK(vkWaitForFences(device.device, 1, &w->fence, VK_TRUE, UINT64_MAX));
    clock.lap(1);

    const ViewportRegion region = viewport_region(ui.viewport_pixels, w->swapchain.extent, options.viewport_scale);
    bool direct = false;
    if (Result r = prepare_scene_target(*w, region, &direct); !r) return fail(std::move(r));
    update_scene(*w, ui, model);
    clock.lap(2);

    const std::optional<uint32_t> image_index = acquire_image(*w);
    if (!image_index) {
      recreate = true;
      continue;
    }
    clock.lap(3);
    VK_CHECK(vkResetFences(device.device, 1, &w->fence));

    const bool shoot = !options.screenshot.empty() && frame + 1 >= options.after_frames;
    if (shoot && !w->readback.buffer) {
      const VkExtent2D extent = w->swapchain.extent;
      render::createBuffer(w->readback, device, VkDeviceSize{extent.width} * extent.height * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
    }
    VK_CHECK(vkResetCommandBuffer(w->cmd, 0));
    record_frame(*w, w->cmd, *image_index, region, direct, shoot);
    clock.lap(4);
    if (!submit_and_present(*w, *image_index)) recreate = true;

    if (shoot) {
      if (Result r = write_screenshot(*w, options.screenshot); !r) return fail(std::move(r));
      break;
    }
    ++frame;
    if (benching) {
      clock.lap(5);
      if (frame > warmup) record_bench_sample(*w, result, (now_seconds() - frame_start) * 1000.0, clock.phase);
      if (static_cast<int>(result.frame_ms.size()) >= options.bench_frames) break;
    }
  }

  // ---- shut-down (the Window's destructor, in reverse order of creation) ----
  w.reset();
  result.validation_errors = render::validation_counts().errors;
  if (result.validation_errors > 0 && result.status) {
    return fail(failure(kExitFailure, "edit: the Vulkan validation layers reported " + std::to_string(result.validation_errors) + " error(s)"));
  }
  return result;
}

}  // namespace meihua::ui
