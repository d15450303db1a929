#include "ui/stage_pick.h"

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {

const Pole* find_pole(std::span<const Pole> poles, int id) {
  for (const Pole& p : poles) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

}  // namespace

PickRay viewport_ray(const render::OrbitCamera& camera, glm::vec2 pixel, glm::vec2 size) {
  const float w = std::max(size.x, 1.0f), h = std::max(size.y, 1.0f);
  const glm::mat4 inv = glm::inverse(camera.projection(w / h) * camera.view());
  const float nx = pixel.x / w * 2.0f - 1.0f, ny = pixel.y / h * 2.0f - 1.0f;
  // Vulkan depth runs 0 (near) to 1 (far).
  glm::vec4 a = inv * glm::vec4(nx, ny, 0.0f, 1.0f);
  glm::vec4 b = inv * glm::vec4(nx, ny, 1.0f, 1.0f);
  a /= a.w;
  b /= b.w;
  PickRay r;
  r.origin = camera.position();
  const glm::vec3 d = glm::vec3(b) - glm::vec3(a);
  r.dir = glm::length(d) > 0.0f ? glm::normalize(d) : glm::vec3(0.0f, 0.0f, -1.0f);
  return r;
}

std::optional<glm::vec2> viewport_point(const render::OrbitCamera& camera, glm::vec3 p, glm::vec2 size) {
  const float w = std::max(size.x, 1.0f), h = std::max(size.y, 1.0f);
  const glm::vec4 c = camera.projection(w / h) * camera.view() * glm::vec4(p, 1.0f);
  if (c.w <= 1e-4f) return std::nullopt;
  return glm::vec2((c.x / c.w * 0.5f + 0.5f) * w, (c.y / c.w * 0.5f + 0.5f) * h);
}

std::optional<glm::vec2> ray_plane(const PickRay& ray, float height) {
  if (std::abs(ray.dir.y) < 1e-6f) return std::nullopt;
  const float t = (height - ray.origin.y) / ray.dir.y;
  if (!(t > 0.0f) || !std::isfinite(t)) return std::nullopt;
  const glm::vec3 p = ray.origin + t * ray.dir;
  return glm::vec2(p.x, p.z);
}

std::optional<PoleHit> pick_pole(const PickRay& ray, std::span<const Pole> poles, float slack) {
  std::optional<PoleHit> best;
  auto consider = [&](const Pole& pole, float t, bool top) {
    if (!(t > 0.0f) || (best && t >= best->distance)) return;
    best = PoleHit{pole.id, t, ray.origin + t * ray.dir, top};
  };
  for (const Pole& pole : poles) {
    const float r = pole.radius + std::max(slack, 0.0f);
    // The top disc: the plane y = height, within r of the axis.
    if (std::abs(ray.dir.y) > 1e-6f) {
      const float t = (pole.height - ray.origin.y) / ray.dir.y;
      const glm::vec3 p = ray.origin + t * ray.dir;
      if (glm::length(glm::vec2(p.x, p.z) - pole.ground) <= r) consider(pole, t, true);
    }
    // The side: |(o + t d).xz - ground| = r with 0 <= y <= height (the nearer root).
    const glm::vec2 o(ray.origin.x - pole.ground.x, ray.origin.z - pole.ground.y);
    const glm::vec2 d(ray.dir.x, ray.dir.z);
    const float a = glm::dot(d, d);
    if (a < 1e-12f) continue;
    const float b = 2.0f * glm::dot(o, d), c = glm::dot(o, o) - r * r;
    const float disc = b * b - 4.0f * a * c;
    if (disc < 0.0f) continue;
    const float sq = std::sqrt(disc);
    for (const float t : {(-b - sq) / (2.0f * a), (-b + sq) / (2.0f * a)}) {
      const float y = ray.origin.y + t * ray.dir.y;
      if (t > 0.0f && y >= 0.0f && y <= pole.height) {
        consider(pole, t, false);
        break;
      }
    }
  }
  return best;
}

std::optional<int> overlapping_pole(std::span<const Pole> poles, glm::vec2 at, float radius, int ignore_id) {
  for (const Pole& p : poles) {
    if (p.id != ignore_id && glm::length(p.ground - at) <= p.radius + radius) return p.id;
  }
  return std::nullopt;
}

std::vector<glm::vec3> route_path(std::span<const Pole> poles, RouteStance from, std::span<const RouteMove> moves,
                                  int jump_segments) {
  std::vector<glm::vec3> path;
  auto middle = [&](RouteStance s, glm::vec3* out) {
    const Pole* l = find_pole(poles, s.left);
    const Pole* r = find_pole(poles, s.right);
    if (!l || !r) return false;
    *out = 0.5f * (l->top() + r->top()) + glm::vec3(0.0f, 0.05f, 0.0f);
    return true;
  };
  glm::vec3 at;
  if (moves.empty() || !middle(from, &at)) return path;
  path.push_back(at);
  for (const RouteMove& m : moves) {
    glm::vec3 next;
    if (!middle({m.item.left_pole, m.item.right_pole}, &next)) return {};
    if (m.item.kind == RoutineItem::Kind::jump) {
      const int n = std::max(jump_segments, 2);
      const float rise = std::min(0.6f, glm::length(next - at) / 3.0f);
      for (int i = 1; i <= n; ++i) {
        const float s = static_cast<float>(i) / static_cast<float>(n);
        glm::vec3 p = glm::mix(at, next, s);
        p.y += 4.0f * rise * s * (1.0f - s);
        path.push_back(p);
      }
    } else if (glm::length(next - at) > 1e-5f) {
      path.push_back(next);
    }
    at = next;
  }
  if (path.size() < 2) path.push_back(at);  // moves that stay put: a dot
  return path;
}

}  // namespace meihua::ui
