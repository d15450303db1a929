// render/scene_renderer: golden images. A few demo frames rendered at 320x180 on the
// active device (lavapipe in CI) are compared with the reference PNGs in
// tests/render/golden/ by the RMSE of their RGB channels (0-255 units).
//
// Tolerance: kMaxRmse = 2.0. The same lavapipe renders these frames bit-identically
// (RMSE 0); what may legitimately move pixels is another rasteriser or LLVM version
// (edge coverage, shadow-compare rounding, sRGB encode): a few hundred edge pixels off
// by a few levels is RMSE well under 1. A real regression moves far more: the
// sensitivity test below shows that turning the camera by one degree or switching the
// lion head off already gives an RMSE above 2.
//
// Update the references after an intended change of the picture:
//   MEIHUA_UPDATE_GOLDEN=1 ctest --test-dir build -R render.Golden
// (writes tests/render/golden/*.png; look at them before committing). On a failure the
// rendered image and an amplified difference image are written to
// <build>/golden-diff/<name>.png and <name>_diff.png.
#include "render/gpu_layout.h"
#include "render/image_io.h"
#include "render/offscreen.h"
#include "render/performance_scene.h"
#include "render/vk_test_env.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace meihua::render {
namespace {

using testing::VulkanFixture;

constexpr uint32_t kWidth = 320, kHeight = 180;
constexpr double kMaxRmse = 2.0;

double rmse(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  if (a.size() != b.size() || a.empty()) return 1e9;
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < a.size(); i += 4) {
    for (int c = 0; c < 3; ++c) {
      const double d = double(a[i + c]) - double(b[i + c]);
      sum += d * d;
      ++n;
    }
  }
  return std::sqrt(sum / static_cast<double>(n));
}

std::filesystem::path golden_dir() { return std::filesystem::path(MEIHUA_SOURCE_DIR) / "tests/render/golden"; }

struct Golden : VulkanFixture {
  std::optional<PerformanceScene> scene;
  SceneRenderer renderer;
  Offscreen offscreen;

  void SetUp() override {
    VulkanFixture::SetUp();
    if (IsSkipped() || HasFatalFailure()) return;
    scene.emplace();
    RendererOptions o;
    o.width = kWidth;
    o.height = kHeight;
    // Fixed, not device-dependent, so every device renders the same scene.
    o.msaa = 1;
    o.shadow_map_size = 1024;
    o.performer_detail.segments = 24;
    o.lion_detail.segments = 20;
    ASSERT_TRUE(createSceneRenderer(renderer, device, o));
    createOffscreen(offscreen, device);
  }
  void TearDown() override {
    destroyOffscreen(offscreen, device);
    destroySceneRenderer(renderer, device);
    VulkanFixture::TearDown();
  }

  std::vector<uint8_t> render(const SceneFrame& frame) {
    std::vector<uint8_t> rgba;
    renderFrame(offscreen, device, renderer, frame, &rgba);
    return rgba;
  }

  void check(const std::string& name, const std::vector<uint8_t>& rgba) {
    const std::filesystem::path ref = golden_dir() / (name + ".png");
    const char* update = std::getenv("MEIHUA_UPDATE_GOLDEN");
    if (update && *update && std::string(update) != "0") {
      const Status written = write_png(ref.string(), kWidth, kHeight, rgba);
      ASSERT_TRUE(written) << written.message;
      std::printf("updated %s\n", ref.string().c_str());
      return;
    }
    uint32_t w = 0, h = 0;
    std::vector<uint8_t> expected;
    const Status read = read_png(ref.string(), w, h, expected);
    ASSERT_TRUE(read) << read.message << " (create it with MEIHUA_UPDATE_GOLDEN=1, see the top of this file)";
    ASSERT_EQ(w, kWidth);
    ASSERT_EQ(h, kHeight);
    const double e = rmse(rgba, expected);
    if (e > kMaxRmse) {
      const std::filesystem::path out = std::filesystem::path(MEIHUA_BINARY_DIR) / "golden-diff";
      std::filesystem::create_directories(out);
      std::vector<uint8_t> diff(rgba.size());
      for (size_t i = 0; i < rgba.size(); i += 4) {
        for (int c = 0; c < 3; ++c) {
          diff[i + c] = static_cast<uint8_t>(std::min(255, 8 * std::abs(int(rgba[i + c]) - int(expected[i + c]))));
        }
        diff[i + 3] = 255;
      }
      write_png((out / (name + ".png")).string(), kWidth, kHeight, rgba);
      write_png((out / (name + "_diff.png")).string(), kWidth, kHeight, diff);
      ADD_FAILURE() << name << ": RMSE " << e << " > " << kMaxRmse << "; wrote " << (out / (name + "_diff.png")).string();
    }
  }

  // Times that show the routine: the start, a step, a jump in the air, a late gesture.
  double jump_time() const {
    const auto& jumps = scene->performance().timeline.jumps;
    return jumps.empty() ? 1.0 : 0.5 * (jumps.front().takeoff + jumps.front().landing);
  }
};

TEST_F(Golden, DemoStart) { check("demo_start", render(scene->frame(0.0, 16.0f / 9.0f))); }

TEST_F(Golden, DemoStep) { check("demo_step", render(scene->frame(9.3, 16.0f / 9.0f))); }

TEST_F(Golden, DemoJumpInFlight) { check("demo_jump", render(scene->frame(jump_time(), 16.0f / 9.0f))); }

TEST_F(Golden, DemoLateDualQuaternion) {
  renderer.skinning = SkinningMethod::dqs;
  check("demo_late_dqs", render(scene->frame(scene->duration() * 0.8, 16.0f / 9.0f)));
}

TEST_F(Golden, SameFrameTwiceIsIdentical) {
  const SceneFrame f = scene->frame(9.3, 16.0f / 9.0f);
  EXPECT_EQ(rmse(render(f), render(f)), 0.0);
}

TEST_F(Golden, ToleranceCatchesSmallChanges) {
  const SceneFrame f = scene->frame(jump_time(), 16.0f / 9.0f);
  const auto base = render(f);
  SceneFrame turned = f;
  turned.camera.yaw += deg_to_rad(1.0f);
  EXPECT_GT(rmse(base, render(turned)), kMaxRmse);
  SceneFrame no_head = f;
  no_head.show_lion_head = false;
  EXPECT_GT(rmse(base, render(no_head)), kMaxRmse);
}

// Multisampling (what GPUs get by default) on lavapipe, which has 4x: the MSAA colour
// and depth targets and the resolve run under the validation layers, the picture matches
// the single-sampled golden frame but for its edges, and the edges are smoother (fewer
// pixels differ strongly from their neighbours' average).
TEST_F(Golden, FourTimesMultisampledMatchesTheGoldenFrameButForEdges) {
  if (!(device.color_depth_samples & VK_SAMPLE_COUNT_4_BIT)) GTEST_SKIP() << "the device has no 4x MSAA";
  RendererOptions o = renderer.options;
  o.msaa = 4;
  SceneRenderer msaa;
  ASSERT_TRUE(createSceneRenderer(msaa, device, o));
  ASSERT_EQ(msaa.samples, VK_SAMPLE_COUNT_4_BIT);
  const SceneFrame f = scene->frame(9.3, 16.0f / 9.0f);
  std::vector<uint8_t> smooth;
  renderFrame(offscreen, device, msaa, f, &smooth);
  destroySceneRenderer(msaa, device);
  const std::vector<uint8_t> single = render(f);
  const double e = rmse(smooth, single);
  EXPECT_GT(e, 0.0) << "4x MSAA changed no pixel";
  EXPECT_LT(e, 3.0 * kMaxRmse) << "4x MSAA is not the same picture";
  // Roughness: the sum over pixels of |pixel - mean of its 4 neighbours| (green channel).
  auto roughness = [](const std::vector<uint8_t>& img) {
    double sum = 0.0;
    for (uint32_t y = 1; y + 1 < kHeight; ++y) {
      for (uint32_t x = 1; x + 1 < kWidth; ++x) {
        auto g = [&](uint32_t xx, uint32_t yy) { return double(img[(size_t(yy) * kWidth + xx) * 4 + 1]); };
        sum += std::abs(g(x, y) - 0.25 * (g(x - 1, y) + g(x + 1, y) + g(x, y - 1) + g(x, y + 1)));
      }
    }
    return sum;
  };
  const double r4 = roughness(smooth), r1 = roughness(single);
  std::printf("4x MSAA: RMSE %.3f against 1 sample, roughness %.0f vs %.0f\n", e, r4, r1);
  EXPECT_LT(r4, r1);
}

TEST_F(Golden, PerformerStandsOnThePoleTop) {
  // At t = 0 both feet are planted on pole tops: the lowest skinned vertex of the
  // performer is within 3 cm of the top of the pole under the pelvis.
  const SceneFrame f = scene->frame(0.0, 16.0f / 9.0f);
  ASSERT_FALSE(f.joint_model.empty());
  const glm::vec3 pelvis(f.joint_model[0][3]);
  float top = 0.0f, best = 1e9f;
  for (const ScenePole& p : f.poles) {
    const float d = glm::length(glm::vec2(p.x - pelvis.x, p.z - pelvis.z));
    if (d < best) {
      best = d;
      top = p.height;
    }
  }
  updateSceneFrame(renderer, device, f);
  VkCommandPool pool = createCommandPool(device);
  submitAndWait(device, pool, [&](VkCommandBuffer cmd) { recordSkinning(renderer.skin, cmd, SkinningMethod::lbs); });
  vkDestroyCommandPool(device.device, pool, nullptr);
  ASSERT_NE(renderer.skin.output.data, nullptr) << "needs host-visible device memory (lavapipe)";
  const auto* v = static_cast<const gpu::DrawVertex*>(renderer.skin.output.data);
  float lowest = 1e9f;
  for (uint32_t i = 0; i < renderer.skin.vertex_count; ++i) lowest = std::min(lowest, v[i].position.y);
  EXPECT_NEAR(lowest, top, 0.03f);
}

}  // namespace
}  // namespace meihua::render
