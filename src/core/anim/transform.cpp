#include "core/anim/transform.h"

#include <glm/gtc/matrix_transform.hpp>

namespace meihua {

glm::mat4 Transform::matrix() const {
  glm::mat4 m = glm::mat4_cast(rotation);
  m[3] = glm::vec4(translation, 1.0f);
  return m;
}

Transform compose(const Transform& a, const Transform& b) {
  return {a.translation + a.rotation * b.translation, glm::normalize(a.rotation * b.rotation)};
}

Transform inverse(const Transform& t) {
  const glm::quat r = glm::conjugate(t.rotation);
  return {-(r * t.translation), r};
}

Transform from_matrix(const glm::mat4& m) {
  return {glm::vec3(m[3]), glm::normalize(glm::quat_cast(glm::mat3(m)))};
}

glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to) {
  const float d = glm::dot(from, to);
  if (d < -0.999999f) {
    // Opposite vectors: any axis perpendicular to `from` works; pick the most stable.
    glm::vec3 axis = glm::cross(glm::vec3(1, 0, 0), from);
    if (glm::dot(axis, axis) < 1e-6f) axis = glm::cross(glm::vec3(0, 1, 0), from);
    return glm::angleAxis(kPi, glm::normalize(axis));
  }
  const glm::vec3 c = glm::cross(from, to);
  // Half-angle form: q = (1 + d, c) normalised, exact for unit inputs.
  return glm::normalize(glm::quat(1.0f + d, c.x, c.y, c.z));
}

bool is_finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool is_finite(const glm::quat& q) {
  return std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z) && std::isfinite(q.w);
}

}  // namespace meihua
