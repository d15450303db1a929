#include "core/anim/balance.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <vector>

namespace meihua {
namespace {

// de Leva (1996), adult males: mass as a fraction of the body, centre of mass as a
// fraction of the segment length from the proximal end point (head: from the vertex).
constexpr std::array<BodySegment, 14> kSegments{{
    {"head_neck", 0.0694f, 0.5976f},
    {"trunk", 0.4346f, 0.4486f},
    {"left_upper_arm", 0.0271f, 0.5772f},
    {"left_forearm", 0.0162f, 0.4574f},
    {"left_hand", 0.0061f, 0.0f},  // placed at the palm centre
    {"left_thigh", 0.1416f, 0.4095f},
    {"left_shank", 0.0433f, 0.4459f},
    {"left_foot", 0.0137f, 0.5f},
    {"right_upper_arm", 0.0271f, 0.5772f},
    {"right_forearm", 0.0162f, 0.4574f},
    {"right_hand", 0.0061f, 0.0f},
    {"right_thigh", 0.1416f, 0.4095f},
    {"right_shank", 0.0433f, 0.4459f},
    {"right_foot", 0.0137f, 0.5f},
}};

glm::vec3 position_of(std::span<const glm::mat4> model, int j) { return glm::vec3(model[static_cast<size_t>(j)][3]); }

glm::vec3 along(glm::vec3 a, glm::vec3 b, float f) { return a + (b - a) * f; }

// The point at fraction f of the polyline's length.
glm::vec3 along_polyline(std::span<const glm::vec3> points, float f) {
  float total = 0.0f;
  for (size_t i = 1; i < points.size(); ++i) total += glm::length(points[i] - points[i - 1]);
  if (total <= 0.0f) return points.front();
  float left = f * total;
  for (size_t i = 1; i < points.size(); ++i) {
    const float len = glm::length(points[i] - points[i - 1]);
    if (left <= len || i + 1 == points.size()) return along(points[i - 1], points[i], len > 0.0f ? std::min(left / len, 1.0f) : 0.0f);
    left -= len;
  }
  return points.back();
}

float cross(glm::vec2 o, glm::vec2 a, glm::vec2 b) { return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x); }

// Convex hull (Andrew's monotone chain), counter-clockwise, no repeated points.
std::vector<glm::vec2> convex_hull(std::vector<glm::vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](glm::vec2 a, glm::vec2 b) { return a.x != b.x ? a.x < b.x : a.y < b.y; });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<glm::vec2> hull(2 * pts.size());
  size_t k = 0;
  for (const glm::vec2 p : pts) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0.0f) --k;
    hull[k++] = p;
  }
  for (size_t i = pts.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], pts[i]) <= 0.0f) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);
  return hull;
}

float distance_to_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return glm::length(p - (a + ab * t));
}

}  // namespace

std::span<const BodySegment> body_segments() { return kSegments; }

CentreOfMass centre_of_mass(const Skeleton& skeleton, std::span<const glm::mat4> model, float body_kg, float prop_kg,
                            glm::vec3 prop_position) {
  assert(model.size() >= static_cast<size_t>(kJointCount) && "centre_of_mass: pass one model matrix per joint (kJointCount)");
  assert(body_kg > 0.0f && prop_kg >= 0.0f && "centre_of_mass: the body mass must be > 0 and the prop's >= 0");
  using namespace joint;
  const auto p = [&](int j) { return position_of(model, j); };
  // The crown: the head joint's bind offset to the top of the head, carried by the head.
  const glm::vec3 crown_local(0.0f, skeleton.proportions().height - skeleton.bind_position(head).y, 0.0f);
  const glm::vec3 crown = glm::vec3(model[head] * glm::vec4(crown_local, 1.0f));
  const glm::vec3 hips = 0.5f * (p(left_hip) + p(right_hip));
  const std::array<glm::vec3, 5> trunk{p(neck), p(chest), p(spine), p(pelvis), hips};

  std::array<glm::vec3, kSegments.size()> at{};
  at[0] = along(crown, p(neck), kSegments[0].com_fraction);
  at[1] = along_polyline(trunk, kSegments[1].com_fraction);
  for (int s = 0; s < 2; ++s) {
    const size_t base = 2 + static_cast<size_t>(s) * 6;
    const int shoulder = s == 0 ? left_shoulder : right_shoulder;
    const int elbow = s == 0 ? left_elbow : right_elbow;
    const int wrist = s == 0 ? left_wrist : right_wrist;
    const int hip = s == 0 ? left_hip : right_hip;
    const int knee = s == 0 ? left_knee : right_knee;
    const int ankle = s == 0 ? left_ankle : right_ankle;
    const int toe = s == 0 ? left_toe : right_toe;
    at[base + 0] = along(p(shoulder), p(elbow), kSegments[base + 0].com_fraction);
    at[base + 1] = along(p(elbow), p(wrist), kSegments[base + 1].com_fraction);
    at[base + 2] = glm::vec3(model[static_cast<size_t>(wrist)] *
                             glm::vec4(skeleton.grip_offset(s == 0 ? Side::left : Side::right), 1.0f));
    at[base + 3] = along(p(hip), p(knee), kSegments[base + 3].com_fraction);
    at[base + 4] = along(p(knee), p(ankle), kSegments[base + 4].com_fraction);
    at[base + 5] = along(p(ankle), p(toe), kSegments[base + 5].com_fraction);
  }
  glm::dvec3 sum(0.0);
  for (size_t i = 0; i < kSegments.size(); ++i) sum += glm::dvec3(at[i]) * static_cast<double>(kSegments[i].mass_fraction * body_kg);
  sum += glm::dvec3(prop_position) * static_cast<double>(prop_kg);
  CentreOfMass out;
  out.mass = body_kg + prop_kg;
  out.position = glm::vec3(sum / static_cast<double>(out.mass));
  return out;
}

float support_distance(glm::vec2 p, std::span<const SupportDisc> discs) {
  if (discs.empty()) return std::numeric_limits<float>::infinity();
  constexpr int kSides = 64;
  std::vector<glm::vec2> points;
  points.reserve(discs.size() * kSides);
  for (const SupportDisc& d : discs) {
    for (int i = 0; i < kSides; ++i) {
      const float a = 6.28318530717958647692f * static_cast<float>(i) / kSides;
      points.push_back(d.centre + d.radius * glm::vec2(std::cos(a), std::sin(a)));
    }
  }
  const std::vector<glm::vec2> hull = convex_hull(std::move(points));
  if (hull.size() < 3) {
    return hull.empty() ? glm::length(p - discs.front().centre) : distance_to_segment(p, hull.front(), hull.back());
  }
  float nearest = std::numeric_limits<float>::infinity();
  bool inside = true;
  for (size_t i = 0; i < hull.size(); ++i) {
    const glm::vec2 a = hull[i], b = hull[(i + 1) % hull.size()];
    nearest = std::min(nearest, distance_to_segment(p, a, b));
    if (cross(a, b, p) < 0.0f) inside = false;
  }
  return inside ? -nearest : nearest;
}

}  // namespace meihua
