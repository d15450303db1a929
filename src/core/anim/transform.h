// meihua core: rigid transforms and small math helpers shared by every job.
// Space conventions: right-handed, +Y up, metres, radians. The performer faces +Z in
// its bind pose and its left side is +X (glTF).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>

namespace meihua {

// A rigid transform: rotate, then translate. Identity by default.
struct Transform {
  glm::vec3 translation{0.0f};
  glm::quat rotation = glm::identity<glm::quat>();

  // The 4x4 matrix M with M * p = rotation * p + translation.
  glm::mat4 matrix() const;
};

// parent * local.matrix() for an affine `parent`, without the products by the local
// matrix's constant last row (0, 0, 0, 1): the same sums, 36 multiplies instead of 64.
// The step of forward kinematics.
inline glm::mat4 child_model(const glm::mat4& parent, const Transform& local) {
  const glm::mat3 r = glm::mat3_cast(local.rotation);
  const glm::vec3& t = local.translation;
  glm::mat4 out;
  out[0] = parent[0] * r[0].x + parent[1] * r[0].y + parent[2] * r[0].z;
  out[1] = parent[0] * r[1].x + parent[1] * r[1].y + parent[2] * r[1].z;
  out[2] = parent[0] * r[2].x + parent[1] * r[2].y + parent[2] * r[2].z;
  out[3] = parent[0] * t.x + parent[1] * t.y + parent[2] * t.z + parent[3];
  return out;
}

// q * (s, 0, 0) and q * (0, 0, s), scaled x and z axes of q: glm's q * v term by term
// (u = q.xyz, uv = u x v, uuv = u x uv, v + 2 (w uv + uuv)) without the products by v's
// zeros, which the compiler may not drop itself (0 * x is not 0 for every float x).
// The same numbers for a finite q, up to the sign of a zero, at a third of the work.
inline glm::vec3 rotate_x(const glm::quat& q, float s) {
  const glm::vec3 uv(0.0f, q.z * s, -(s * q.y));
  const glm::vec3 uuv(-(q.y * (s * q.y)) - (q.z * s) * q.z, (s * q.y) * q.x, q.x * (q.z * s));
  return {s + uuv.x * 2.0f, (uv.y * q.w + uuv.y) * 2.0f, (uv.z * q.w + uuv.z) * 2.0f};
}
inline glm::vec3 rotate_z(const glm::quat& q, float s) {
  const glm::vec3 uv(q.y * s, -(s * q.x), 0.0f);
  const glm::vec3 uuv((s * q.x) * q.z, q.z * (q.y * s), -(q.x * (s * q.x)) - (q.y * s) * q.y);
  return {(uv.x * q.w + uuv.x) * 2.0f, (uv.y * q.w + uuv.y) * 2.0f, s + uuv.z * 2.0f};
}

// A * B as transforms (apply B first).
Transform compose(const Transform& a, const Transform& b);
// The inverse transform.
Transform inverse(const Transform& t);
// Rotation part and translation of a rigid 4x4 matrix (no scale).
Transform from_matrix(const glm::mat4& m);

// The shortest-arc rotation taking unit vector `from` to unit vector `to`; robust when
// they are opposite (rotates by pi about an axis perpendicular to `from`).
glm::quat rotation_between(const glm::vec3& from, const glm::vec3& to);

// True when every component is finite.
bool is_finite(const glm::vec3& v);
bool is_finite(const glm::quat& q);

constexpr float kPi = 3.14159265358979323846f;
constexpr float deg_to_rad(float d) { return d * (kPi / 180.0f); }
constexpr float rad_to_deg(float r) { return r * (180.0f / kPi); }

// std::remainder(x, 2 pi): x less the nearest whole number of turns, in [-pi, pi]. An x
// already in there is its own remainder, exactly, so the library call (some 80
// instructions) is made only for the others; yaw differences nearly always are in there.
inline float remainder_turn(float x) {
  constexpr float turn = 2.0f * kPi;
  return std::fabs(x) <= 0.5f * turn ? x : std::remainder(x, turn);
}

// The same in double precision, into (-pi, pi] (the IK's swivel angles).
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 6.283185307179586476925;
  constexpr double kPiD = 3.141592653589793238463;
  if (a > -kPiD && a <= kPiD) return a;
  a = std::remainder(a, kTwoPi);
  return a <= -kPiD ? a + kTwoPi : a;
}

// From yaw a toward yaw b by the fraction f, the short way round.
inline float lerp_yaw(float a, float b, float f) { return a + remainder_turn(b - a) * f; }

// Degrees per radian, where angles are shown or written in degrees (files, the editor).
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

// The ground-plane part (x, z) of a world point.
inline glm::vec2 xz(const glm::vec3& v) { return {v.x, v.z}; }

}  // namespace meihua
