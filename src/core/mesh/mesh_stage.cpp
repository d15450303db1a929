// The stage meshes (mesh.h): a plum-blossom pole and the floor grid.
#include "mesh_common.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace meihua {

using mesh_detail::Color;

Mesh build_pole_mesh(float radius, float height, int segments, glm::u8vec4 side_color, glm::u8vec4 top_color) {
  Mesh m;
  if (!(radius > 0.0f) || !(height > 0.0f) || !std::isfinite(radius) || !std::isfinite(height)) return m;
  const int seg = std::clamp(segments, 3, 1024);
  const uint32_t n = static_cast<uint32_t>(seg);
  for (int j = 0; j < seg; ++j) {
    const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(seg);
    const glm::vec3 radial{std::sin(phi), 0.0f, std::cos(phi)};
    for (float y : {0.0f, height}) {
      m.positions.push_back(radial * radius + glm::vec3(0, y, 0));
      m.normals.push_back(radial);
      m.colors.push_back(side_color);
    }
  }
  // Side: vertex 2j is the bottom, 2j + 1 the top; phi turns from +Z toward +X, so
  // (bottom j, bottom j+1, top j) faces outward.
  for (uint32_t j = 0; j < n; ++j) {
    const uint32_t b0 = 2 * j, t0 = 2 * j + 1, b1 = 2 * ((j + 1) % n), t1 = b1 + 1;
    m.indices.insert(m.indices.end(), {b0, b1, t0, t0, b1, t1});
  }
  const uint32_t centre = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back({0.0f, height, 0.0f});
  m.normals.push_back({0, 1, 0});
  m.colors.push_back(top_color);
  for (int j = 0; j < seg; ++j) {
    const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(seg);
    m.positions.push_back({std::sin(phi) * radius, height, std::cos(phi) * radius});
    m.normals.push_back({0, 1, 0});
    m.colors.push_back(top_color);
  }
  for (uint32_t j = 0; j < n; ++j) m.indices.insert(m.indices.end(), {centre, centre + 1 + j, centre + 1 + (j + 1) % n});
  return m;
}

Mesh build_floor_grid(float half_extent, int cells, glm::u8vec4 color_a, glm::u8vec4 color_b) {
  Mesh m;
  if (!(half_extent > 0.0f) || !std::isfinite(half_extent)) return m;
  const int n = std::clamp(cells, 1, 1024);
  const float step = 2.0f * half_extent / static_cast<float>(n);
  m.positions.reserve(static_cast<size_t>(4 * n * n));
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      const float x0 = -half_extent + step * static_cast<float>(i), z0 = -half_extent + step * static_cast<float>(k);
      const uint32_t b = static_cast<uint32_t>(m.positions.size());
      const Color c = (i + k) % 2 == 0 ? color_a : color_b;
      for (auto [dx, dz] : {std::pair{0.0f, 0.0f}, {0.0f, step}, {step, 0.0f}, {step, step}}) {
        m.positions.push_back({x0 + dx, 0.0f, z0 + dz});
        m.normals.push_back({0, 1, 0});
        m.colors.push_back(c);
      }
      // (x0,z0) -> (x0,z1) -> (x1,z0) is CCW seen from +Y.
      m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b + 2, b + 1, b + 3});
    }
  }
  return m;
}


}  // namespace meihua
