#include "render/scene_bounds.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>

namespace meihua::render {

PoleBounds pole_bounds(std::span<const ScenePole> poles) {
  PoleBounds b;
  for (const ScenePole& p : poles) {
    b.box_lo = glm::min(b.box_lo, glm::vec3(p.x - p.radius, 0.0f, p.z - p.radius));
    b.box_hi = glm::max(b.box_hi, glm::vec3(p.x + p.radius, p.height, p.z + p.radius));
    b.axis_lo = glm::min(b.axis_lo, glm::vec3(p.x, 0.0f, p.z));
    b.axis_hi = glm::max(b.axis_hi, glm::vec3(p.x, 0.0f, p.z));
  }
  return b;
}

void performer_bounds(const glm::vec3& root, glm::vec3& lo, glm::vec3& hi) {
  lo = root - glm::vec3(1.2f, root.y, 1.2f);
  hi = root + glm::vec3(1.2f, 1.3f, 1.2f);
}

void light_bounds(const glm::vec3& performer_lo, const glm::vec3& performer_hi, const PoleBounds& poles, bool any_poles,
                  glm::vec3& lo, glm::vec3& hi) {
  lo = performer_lo;
  hi = performer_hi;
  if (any_poles) {
    lo = glm::min(lo, poles.box_lo - glm::vec3(1.2f, 0.0f, 1.2f));
    hi = glm::max(hi, poles.box_hi + glm::vec3(1.2f, 2.2f, 1.2f));
  }
}

SunFrustum sun_frustum(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& sun_direction) {
  const glm::vec3 centre = (lo + hi) * 0.5f;
  const float radius = std::max(1.0f, 0.5f * glm::length(hi - lo) + 0.3f);
  SunFrustum f;
  f.view = glm::lookAt(centre + sun_direction * (radius * 2.0f), centre, glm::vec3(0, 1, 0));
  f.projection = glm::ortho(-radius, radius, -radius, radius, 0.1f, radius * 4.0f);
  return f;
}

glm::vec4 floor_shadow_rect(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& sun_direction,
                            const glm::vec2& mat_centre, const glm::vec2& mat_half, float margin, float floor_half) {
  glm::vec2 flo(lo.x, lo.z), fhi(hi.x, hi.z);
  for (int c = 0; c < 8; ++c) {
    const glm::vec3 p((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
    const glm::vec2 q = glm::vec2(p.x, p.z) - glm::vec2(sun_direction.x, sun_direction.z) * (p.y / sun_direction.y);
    flo = glm::min(flo, q);
    fhi = glm::max(fhi, q);
  }
  // The mat (and its border) lies inside it too: the plain floor's pipeline draws no mat.
  flo = glm::min(flo, mat_centre - mat_half) - glm::vec2(margin);
  fhi = glm::max(fhi, mat_centre + mat_half) + glm::vec2(margin);
  const glm::vec2 edge(floor_half);
  flo = glm::clamp(flo, -edge, edge);
  fhi = glm::clamp(fhi, -edge, edge);
  return glm::vec4(flo, glm::max(flo, fhi));
}

}  // namespace meihua::render
