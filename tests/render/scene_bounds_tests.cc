// render/scene_bounds.h: the boxes and the sun frustum the renderer fits its shadows to.
#include "render/scene_bounds.h"

#include <gtest/gtest.h>

#include <vector>

namespace meihua::render {
namespace {

void expect_near(const glm::vec3& got, const glm::vec3& want) {
  EXPECT_NEAR(got.x, want.x, 1e-6f);
  EXPECT_NEAR(got.y, want.y, 1e-6f);
  EXPECT_NEAR(got.z, want.z, 1e-6f);
}

ScenePole pole(float x, float z, float height, float radius) {
  ScenePole p;
  p.x = x;
  p.z = z;
  p.height = height;
  p.radius = radius;
  return p;
}

TEST(SceneBounds, PoleBoxesAndAxes) {
  const std::vector<ScenePole> poles{pole(-1.0f, 0.0f, 1.2f, 0.15f), pole(2.0f, 3.0f, 1.6f, 0.2f)};
  const PoleBounds b = pole_bounds(poles);
  expect_near(b.box_lo, glm::vec3(-1.15f, 0.0f, -0.15f));
  expect_near(b.box_hi, glm::vec3(2.2f, 1.6f, 3.2f));
  expect_near(b.axis_lo, glm::vec3(-1.0f, 0.0f, 0.0f));
  expect_near(b.axis_hi, glm::vec3(2.0f, 0.0f, 3.0f));
  const PoleBounds none = pole_bounds({});
  EXPECT_GT(none.box_lo.x, none.box_hi.x);  // empty
}

TEST(SceneBounds, LightBoxHoldsPerformerAndPolesWithRoomToJump) {
  glm::vec3 plo, phi;
  performer_bounds(glm::vec3(0.5f, 2.0f, 0.0f), plo, phi);
  expect_near(plo, glm::vec3(-0.7f, 0.0f, -1.2f));  // down to the floor
  expect_near(phi, glm::vec3(1.7f, 3.3f, 1.2f));
  const std::vector<ScenePole> poles{pole(0.0f, 0.0f, 1.5f, 0.1f), pole(0.0f, 5.0f, 1.5f, 0.1f)};
  glm::vec3 lo, hi;
  light_bounds(plo, phi, pole_bounds(poles), true, lo, hi);
  expect_near(lo, glm::vec3(-1.3f, 0.0f, -1.3f));
  expect_near(hi, glm::vec3(1.7f, 3.7f, 6.3f));  // poles 1.5 m + 2.2 m; the far pole + 1.2 m
  light_bounds(plo, phi, pole_bounds(poles), false, lo, hi);
  EXPECT_EQ(lo, plo);
  EXPECT_EQ(hi, phi);
}

TEST(SceneBounds, SunFrustumContainsTheBox) {
  const glm::vec3 sun = glm::normalize(glm::vec3(-0.45f, 0.80f, 0.50f));
  const glm::vec3 lo(-2.0f, 0.0f, -1.0f), hi(3.0f, 3.5f, 4.0f);
  const SunFrustum f = sun_frustum(lo, hi, sun);
  const glm::mat4 m = f.projection * f.view;
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const glm::vec4 clip = m * glm::vec4(p, 1.0f);
    EXPECT_LE(std::abs(clip.x / clip.w), 1.0f) << c;
    EXPECT_LE(std::abs(clip.y / clip.w), 1.0f) << c;
    EXPECT_GE(clip.z / clip.w, -1.0f) << c;  // depth inside [-1, 1] (or [0, 1], as glm is configured)
    EXPECT_LE(clip.z / clip.w, 1.0f) << c;
  }
  // It looks toward the box along -sun: the box centre lies on the view axis.
  const glm::vec4 centre = f.view * glm::vec4((lo + hi) * 0.5f, 1.0f);
  EXPECT_NEAR(centre.x, 0.0f, 1e-5f);
  EXPECT_NEAR(centre.y, 0.0f, 1e-5f);
  EXPECT_LT(centre.z, 0.0f);
}

TEST(SceneBounds, FloorShadowRectCoversTheProjectedBoxAndTheMat) {
  const glm::vec3 sun = glm::normalize(glm::vec3(-0.45f, 0.80f, 0.50f));
  const glm::vec3 lo(-1.0f, 0.0f, -1.0f), hi(1.0f, 2.0f, 1.0f);
  const glm::vec4 r = floor_shadow_rect(lo, hi, sun, glm::vec2(0.0f), glm::vec2(0.5f), 0.5f, 60.0f);
  // The top corners' shadows fall away from the sun: +x and -z of the box.
  const float dx = 2.0f * 0.45f / 0.80f, dz = 2.0f * 0.50f / 0.80f;
  EXPECT_NEAR(r.x, -1.0f - 0.5f, 1e-5f);
  EXPECT_NEAR(r.y, -1.0f - dz - 0.5f, 1e-5f);
  EXPECT_NEAR(r.z, 1.0f + dx + 0.5f, 1e-5f);
  EXPECT_NEAR(r.w, 1.0f + 0.5f, 1e-5f);
  // A mat larger than the shadows widens it; the floor's edge clamps it.
  const glm::vec4 wide = floor_shadow_rect(lo, hi, sun, glm::vec2(0.0f), glm::vec2(5.0f), 0.5f, 4.0f);
  EXPECT_EQ(wide, glm::vec4(-4.0f, -4.0f, 4.0f, 4.0f));
}

}  // namespace
}  // namespace meihua::render
