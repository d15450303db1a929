// meihua render: the stage bounds a frame's lighting is fitted to, as pure functions (no
// Vulkan): the poles' boxes, the box the sun's shadow frustum covers, the frustum itself
// and the floor rectangle where shadows can fall. updateSceneFrame (scene_renderer.cpp)
// uses them; tests/render/scene_bounds_tests.cc checks them.
#pragma once

#include "render/scene.h"

#include <glm/glm.hpp>

#include <span>

namespace meihua::render {

// The poles' bounds: `box` with their radius and height, `axis` of their axes on the
// floor (y = 0). With no poles both are empty (lo = +1e9, hi = -1e9).
struct PoleBounds {
  glm::vec3 box_lo{1e9f}, box_hi{-1e9f};
  glm::vec3 axis_lo{1e9f}, axis_hi{-1e9f};
};
PoleBounds pole_bounds(std::span<const ScenePole> poles);

// Room for the performer around its root (pelvis) joint: 1.2 m to each side, from the
// floor to 1.3 m above the root.
void performer_bounds(const glm::vec3& root, glm::vec3& lo, glm::vec3& hi);

// The box the sun's shadow frustum covers: the performer's box and, with poles, their
// box grown by 1.2 m around and 2.2 m above (room to jump).
void light_bounds(const glm::vec3& performer_lo, const glm::vec3& performer_hi, const PoleBounds& poles, bool any_poles,
                  glm::vec3& lo, glm::vec3& hi);

// The sun's view and orthographic projection for the box [lo, hi]: looking along
// -sun_direction (unit, toward the sun) at the box's centre from twice the radius of its
// bounding sphere (at least 1 m, +0.3 m), depth 0.1 m to 4 radii.
struct SunFrustum {
  glm::mat4 view{1.0f};
  glm::mat4 projection{1.0f};
};
SunFrustum sun_frustum(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& sun_direction);

// The floor rectangle (x0, z0, x1, z1) where a shadow can fall: the casters' box [lo, hi]
// and its corners' projection along the sun onto y = 0, together with the mat (centre,
// half size), grown by `margin` and clamped to the floor square [-floor_half, floor_half]^2.
// sun_direction.y must be > 0.
glm::vec4 floor_shadow_rect(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& sun_direction,
                            const glm::vec2& mat_centre, const glm::vec2& mat_half, float margin, float floor_half);

}  // namespace meihua::render
