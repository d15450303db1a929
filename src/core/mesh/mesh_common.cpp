#include "mesh_common.h"

#include <algorithm>
#include <cmath>

namespace meihua::mesh_detail {

float smoothstep(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

Color mix_color(Color a, Color b, float t) {
  const glm::vec4 c = glm::mix(glm::vec4(a), glm::vec4(b), std::clamp(t, 0.0f, 1.0f));
  return Color(glm::round(c));
}

void append_tube_indices(std::vector<uint32_t>& indices, uint32_t base, int rings, int segments) {
  const uint32_t seg = static_cast<uint32_t>(segments);
  const uint32_t pole0 = base;
  const uint32_t first = base + 1;
  const uint32_t pole1 = first + static_cast<uint32_t>(rings) * seg;
  auto at = [&](int ring, uint32_t j) { return first + static_cast<uint32_t>(ring) * seg + (j % seg); };
  for (uint32_t j = 0; j < seg; ++j) indices.insert(indices.end(), {pole0, at(0, j + 1), at(0, j)});
  for (int r = 0; r + 1 < rings; ++r) {
    for (uint32_t j = 0; j < seg; ++j) {
      indices.insert(indices.end(), {at(r, j), at(r, j + 1), at(r + 1, j)});
      indices.insert(indices.end(), {at(r, j + 1), at(r + 1, j + 1), at(r + 1, j)});
    }
  }
  for (uint32_t j = 0; j < seg; ++j) indices.insert(indices.end(), {pole1, at(rings - 1, j), at(rings - 1, j + 1)});
}

void accumulate_normals(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                        size_t first_index, std::vector<glm::vec3>& normals) {
  normals.resize(positions.size(), glm::vec3(0.0f));
  for (size_t t = first_index; t + 2 < indices.size(); t += 3) {
    const glm::vec3& a = positions[indices[t]];
    const glm::vec3& b = positions[indices[t + 1]];
    const glm::vec3& c = positions[indices[t + 2]];
    const glm::vec3 n = glm::cross(b - a, c - a);
    normals[indices[t]] += n;
    normals[indices[t + 1]] += n;
    normals[indices[t + 2]] += n;
  }
}

void normalize_all(std::vector<glm::vec3>& normals) {
  for (glm::vec3& n : normals) {
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0.0f, 1.0f, 0.0f);
  }
}

int clamp_segments(const MeshDetail& d) { return std::clamp(d.segments, 6, 512); }

}  // namespace meihua::mesh_detail
