// meihua core, internal: what the mesh builders (mesh_performer.cpp, mesh_lion.cpp,
// mesh_stage.cpp) share: tube topology, area-weighted normals, colour blending.
// Not part of the core's interface.
#pragma once

#include "core/mesh/mesh.h"

#include <cstdint>
#include <vector>

namespace meihua::mesh_detail {

using Color = glm::u8vec4;

// The palette (sRGB, opaque), in one place so the products read as one costume.
struct Palette {
  // The performer.
  static constexpr Color skin{224, 172, 134, 255};
  static constexpr Color hair{28, 22, 20, 255};
  static constexpr Color top{24, 24, 28, 255};
  static constexpr Color red{196, 22, 30, 255};
  static constexpr Color gold{236, 178, 32, 255};
  static constexpr Color shoe{16, 16, 18, 255};
  static constexpr Color sole{232, 230, 222, 255};
  // The lion head.
  static constexpr Color lion_red{214, 36, 32, 255};
  static constexpr Color lion_gold{250, 196, 40, 255};
  static constexpr Color lion_green{34, 158, 72, 255};
  static constexpr Color white{246, 246, 240, 255};
  static constexpr Color black{12, 12, 14, 255};
  static constexpr Color mouth{104, 10, 22, 255};
  static constexpr Color mirror{214, 220, 230, 255};
};

float smoothstep(float e0, float e1, float x);
Color mix_color(Color a, Color b, float t);

// MeshDetail::segments clamped to what the builders accept.
int clamp_segments(const MeshDetail& d);

// Vertex order of a capped tube: pole0, ring 0 .. ring n-1 (`segments` each), pole1.
// Ring angle grows from u toward v with u x v = the tube axis, so these windings face
// outward (CCW seen from outside).
void append_tube_indices(std::vector<uint32_t>& indices, uint32_t base, int rings, int segments);
// Area-weighted vertex normals (not normalised) of the triangles from `first_index` on,
// added into `normals` (resized to the positions, new entries zero).
void accumulate_normals(const std::vector<glm::vec3>& positions, const std::vector<uint32_t>& indices,
                        size_t first_index, std::vector<glm::vec3>& normals);
// Every normal to unit length (+Y for a zero one).
void normalize_all(std::vector<glm::vec3>& normals);

}  // namespace meihua::mesh_detail
