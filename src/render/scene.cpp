#include "render/scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace meihua::render {

glm::vec3 OrbitCamera::position() const {
  const float cp = std::cos(pitch);
  return target + distance * glm::vec3(cp * std::sin(yaw), std::sin(pitch), cp * std::cos(yaw));
}

glm::mat4 OrbitCamera::view() const { return glm::lookAt(position(), target, glm::vec3(0.0f, 1.0f, 0.0f)); }

glm::mat4 OrbitCamera::projection(float aspect) const {
  glm::mat4 p = glm::perspective(fov_y, std::max(aspect, 1e-3f), near_plane, far_plane);
  p[1][1] *= -1.0f;
  return p;
}

void OrbitCamera::orbit(float delta_yaw, float delta_pitch) {
  yaw += delta_yaw;
  pitch = std::clamp(pitch + delta_pitch, -1.55f, 1.55f);
}

void OrbitCamera::pan(float right, float up) {
  const glm::mat4 v = view();
  const glm::vec3 r(v[0][0], v[1][0], v[2][0]);
  const glm::vec3 u(v[0][1], v[1][1], v[2][1]);
  const float scale = 2.0f * distance * std::tan(fov_y * 0.5f);
  target += (r * right + u * up) * scale;
}

void OrbitCamera::zoom(float factor) { distance = std::clamp(distance * factor, 0.2f, 500.0f); }

OrbitCamera frame_stage(std::span<const ScenePole> poles, float aspect) {
  OrbitCamera cam;
  if (poles.empty()) {
    cam.target = {0.0f, 1.0f, 0.0f};
    cam.distance = 5.0f;
    return cam;
  }
  glm::vec3 lo(1e9f), hi(-1e9f);
  glm::vec2 mean(0.0f);
  for (const ScenePole& p : poles) {
    lo = glm::min(lo, glm::vec3(p.x - p.radius, 0.0f, p.z - p.radius));
    hi = glm::max(hi, glm::vec3(p.x + p.radius, p.height + 1.9f, p.z + p.radius));
    mean += glm::vec2(p.x, p.z) / static_cast<float>(poles.size());
  }
  // Look across the stage's long axis (the principal axis of the pole positions), from
  // the side the performer faces (+Z) and a little to the right (+X).
  float sxx = 0.0f, szz = 0.0f, sxz = 0.0f;
  for (const ScenePole& p : poles) {
    const glm::vec2 d = glm::vec2(p.x, p.z) - mean;
    sxx += d.x * d.x;
    szz += d.y * d.y;
    sxz += d.x * d.y;
  }
  const float axis_angle = 0.5f * std::atan2(2.0f * sxz, sxx - szz);  // long axis direction in (x, z)
  glm::vec2 across(-std::sin(axis_angle), std::cos(axis_angle));    // perpendicular
  if (across.x + across.y < 0.0f) across = -across;
  const float side = std::atan2(across.x, across.y);
  cam.yaw = side - 0.45f;
  cam.pitch = 0.26f;
  cam.target = (lo + hi) * 0.5f;
  cam.target.y = std::max(1.0f, hi.y * 0.5f);
  const float radius = 0.5f * glm::length(hi - lo);
  // Fit the bounding sphere in the narrower of the two fields of view.
  const float half_fov = 0.5f * std::min(cam.fov_y, 2.0f * std::atan(std::tan(cam.fov_y * 0.5f) * aspect));
  cam.distance = radius / std::sin(half_fov) * 0.75f;
  return cam;
}

}  // namespace meihua::render
