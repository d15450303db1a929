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
  keep_above_floor(*this);
}

void OrbitCamera::pan(float right, float up) {
  const glm::mat4 v = view();
  const glm::vec3 r(v[0][0], v[1][0], v[2][0]);
  const glm::vec3 u(v[0][1], v[1][1], v[2][1]);
  const float scale = 2.0f * distance * std::tan(fov_y * 0.5f);
  target += (r * right + u * up) * scale;
  keep_above_floor(*this);
}

void keep_above_floor(OrbitCamera& cam) {
  const float need = kCameraFloorClearance - cam.target.y;  // the eye's least height above the target
  if (cam.distance * std::sin(cam.pitch) >= need) return;
  if (std::abs(need) < cam.distance) {
    cam.pitch = std::clamp(std::max(cam.pitch, std::asin(need / cam.distance)), -1.55f, 1.55f);
  }
  const float eye_y = cam.target.y + cam.distance * std::sin(cam.pitch);
  if (eye_y < kCameraFloorClearance) cam.target.y += kCameraFloorClearance - eye_y;
}

OrbitCamera frame_performer(std::span<const glm::mat4> joint_model, const glm::mat4& lion_head, const OrbitCamera& from,
                            float aspect, float fill) {
  if (joint_model.empty()) return from;
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::mat4& m : joint_model) {
    lo = glm::min(lo, glm::vec3(m[3]));
    hi = glm::max(hi, glm::vec3(m[3]));
  }
  lo = glm::min(lo, glm::vec3(lion_head[3]));
  hi = glm::max(hi, glm::vec3(lion_head[3]));
  // Joints are bone ends: the body (and the lion head's mass) reaches a little past them.
  lo -= glm::vec3(0.25f);
  hi += glm::vec3(0.25f);
  OrbitCamera cam = from;
  cam.target = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo);
  const float half_y = std::tan(cam.fov_y * 0.5f);
  const float half_x = half_y * std::max(aspect, 1e-3f);
  const float f = std::clamp(fill, 0.05f, 1.0f);
  cam.distance = std::clamp(radius / (f * std::min(half_x, half_y)), 0.5f, 500.0f);
  return cam;
}

void CameraFollow::step(OrbitCamera& cam, const OrbitCamera& framed, float dt, bool follow_distance) {
  if (!primed || !(dt >= 0.0f) || !(tau > 0.0f)) {
    cam.target = framed.target;
    if (follow_distance) cam.distance = framed.distance;
    primed = true;
    return;
  }
  const float a = 1.0f - std::exp(-dt / tau);
  cam.target += (framed.target - cam.target) * a;
  if (follow_distance) cam.distance += (framed.distance - cam.distance) * a;
}

int FollowWindow::samples_each_side() const {
  if (!(step > 0.0) || !(half_width >= 0.0) || !std::isfinite(half_width / step)) return 0;
  return static_cast<int>(std::min(600.0, std::floor(half_width / step + 1e-9)));
}

OrbitCamera follow_camera_at(const OrbitCamera& base, double t, const std::function<OrbitCamera(double)>& framed_at,
                             const FollowWindow& window) {
  const int n = window.samples_each_side();
  const double sigma = window.sigma > 0.0 ? window.sigma : 1.0;
  // Summed in double, in a fixed order from the earliest sample: the same t gives the same
  // bits whichever frames were rendered before.
  glm::dvec3 target(0.0);
  double distance = 0.0, total = 0.0;
  for (int k = -n; k <= n; ++k) {
    const double offset = k * window.step;
    const double w = std::exp(-0.5 * (offset / sigma) * (offset / sigma));
    const OrbitCamera framed = framed_at(t + offset);
    target += w * glm::dvec3(framed.target);
    distance += w * framed.distance;
    total += w;
  }
  OrbitCamera cam = base;
  cam.target = glm::vec3(target / total);
  cam.distance = static_cast<float>(distance / total);
  return cam;
}

void OrbitCamera::zoom(float factor) {
  distance = std::clamp(distance * factor, 0.2f, 500.0f);
  keep_above_floor(*this);
}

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
