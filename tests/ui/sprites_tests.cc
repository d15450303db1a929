// ui/sprites: the key markers baked into ImGui's font atlas (no window, no GPU).
#include "ui/sprites.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {

struct Atlas : ::testing::Test {
  unsigned char* pixels = nullptr;
  int width = 0, height = 0;

  void build(float scale) {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    ImFontConfig font;
    font.SizePixels = std::round(13.0f * scale);
    io.Fonts->AddFontDefault(&font);
    add_marker_sprites(scale);
    ASSERT_TRUE(io.Fonts->Build());
    paint_marker_sprites();
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
    ASSERT_NE(pixels, nullptr);
  }
  void TearDown() override {
    if (ImGui::GetCurrentContext()) ImGui::DestroyContext();
  }
  // RGBA of the texel at (u, v) in [0, 1]^2 of the marker's sprite.
  const unsigned char* texel(Marker m, float u, float v) const {
    int x = 0, y = 0, w = 0, h = 0;
    EXPECT_TRUE(marker_rect(m, x, y, w, h));
    const int tx = x + std::min(w - 1, static_cast<int>(u * static_cast<float>(w)));
    const int ty = y + std::min(h - 1, static_cast<int>(v * static_cast<float>(h)));
    return pixels + (static_cast<size_t>(ty) * static_cast<size_t>(width) + static_cast<size_t>(tx)) * 4;
  }
  // Texels of the marker's sprite for which pred(rgba) holds: how many, and the least and
  // greatest distance from the sprite's centre (texels).
  template <typename P>
  int count(Marker m, P pred) const {
    int n = 0;
    each(m, [&](const unsigned char* t, float) { n += pred(t) ? 1 : 0; });
    return n;
  }
  template <typename P>
  float min_radius(Marker m, P pred) const {
    float r = 1e9f;
    each(m, [&](const unsigned char* t, float d) { if (pred(t)) r = std::min(r, d); });
    return r;
  }
  template <typename P>
  float max_radius(Marker m, P pred) const {
    float r = -1.0f;
    each(m, [&](const unsigned char* t, float d) { if (pred(t)) r = std::max(r, d); });
    return r;
  }
  template <typename F>
  void each(Marker m, F f) const {
    int x = 0, y = 0, w = 0, h = 0;
    ASSERT_TRUE(marker_rect(m, x, y, w, h));
    for (int ty = 0; ty < h; ++ty) {
      for (int tx = 0; tx < w; ++tx) {
        const float dx = static_cast<float>(tx) + 0.5f - 0.5f * static_cast<float>(w);
        const float dy = static_cast<float>(ty) + 0.5f - 0.5f * static_cast<float>(h);
        f(pixels + (static_cast<size_t>(y + ty) * static_cast<size_t>(width) + static_cast<size_t>(x + tx)) * 4,
          std::abs(dx) + std::abs(dy));
      }
    }
  }
  int size(Marker m) const {
    int x = 0, y = 0, w = 0, h = 0;
    EXPECT_TRUE(marker_rect(m, x, y, w, h));
    EXPECT_EQ(w, h);
    return w;
  }
};

TEST_F(Atlas, DiamondIsWhiteInsideDarkOnItsEdgeAndClearInItsCorners) {
  build(1.0f);
  const unsigned char* c = texel(Marker::diamond, 0.5f, 0.5f);
  EXPECT_EQ(c[0], 255);
  EXPECT_EQ(c[3], 255);
  // The corner of the square sprite lies outside the diamond.
  EXPECT_EQ(texel(Marker::diamond, 0.02f, 0.02f)[3], 0);
  // The outline band: mostly covered texels of the outline colour, farther from the
  // centre than any white (fill) texel.
  EXPECT_GT(count(Marker::diamond, [](const unsigned char* t) { return t[3] > 128 && t[0] < 40; }), 0);
  EXPECT_GT(min_radius(Marker::diamond, [](const unsigned char* t) { return t[3] > 128 && t[0] < 40; }),
            max_radius(Marker::diamond, [](const unsigned char* t) { return t[3] == 255 && t[0] == 255; }));
}

TEST_F(Atlas, SelectedDiamondHasAnOrangeOutlineAndIsLarger) {
  build(1.0f);
  EXPECT_GT(size(Marker::diamond_selected), size(Marker::diamond));
  EXPECT_GT(count(Marker::diamond_selected,
                  [](const unsigned char* t) { return t[3] > 128 && t[0] > 230 && t[1] > 140 && t[1] < 180 && t[2] < 60; }),
            0);
}

TEST_F(Atlas, DotIsAWhiteDiscWithSoftEdges) {
  build(1.0f);
  EXPECT_EQ(texel(Marker::dot, 0.5f, 0.5f)[3], 255);
  EXPECT_EQ(texel(Marker::dot, 0.5f, 0.5f)[1], 255);
  EXPECT_EQ(texel(Marker::dot, 0.02f, 0.02f)[3], 0);
  // Somewhere between the centre and the edge the coverage is partial (anti-aliased).
  bool partial = false;
  for (float u = 0.5f; u < 1.0f; u += 0.01f) {
    const int a = texel(Marker::dot, u, u)[3];
    partial = partial || (a > 20 && a < 250);
  }
  EXPECT_TRUE(partial);
}

TEST_F(Atlas, SpritesFollowTheUiScale) {
  build(1.0f);
  const int one = size(Marker::diamond);
  ImGui::DestroyContext();
  build(2.0f);
  EXPECT_NEAR(size(Marker::diamond), 2 * one, 1);
}

}  // namespace
}  // namespace meihua::ui
