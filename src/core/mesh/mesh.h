// meihua core: procedural meshes, so the demo needs no asset files (docs/design.md §1.4): the
// skinned performer built from the skeleton, the lion-head prop, and stage primitives
// (poles, floor).
//
// Every builder is a plain function returning caller-owned data. Units: metres. Colours
// are sRGB rgba8 per vertex. Triangles are CCW seen from outside (front faces), normals
// are unit length and point outward. Each body part, head part and prop part is a
// closed surface: every edge of it is shared by exactly two triangles (the pole and the
// floor are the exceptions, documented below).
#pragma once

#include "core/anim/rig.h"

#include <glm/gtc/type_precision.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace meihua {

// A rigid mesh (props, stage). All arrays have one entry per vertex.
struct Mesh {
  std::vector<glm::vec3> positions;   // metres, in the builder's documented frame
  std::vector<glm::vec3> normals;     // unit, outward
  std::vector<glm::u8vec4> colors;    // sRGB rgba8
  std::vector<uint32_t> indices;      // triangles, 3 per face, CCW front faces

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

// A skinned mesh in the skeleton's bind pose (model space of Skeleton::bind_model()).
struct SkinnedMesh {
  std::vector<glm::vec3> positions;   // bind pose, model space, metres
  std::vector<glm::vec3> normals;     // bind pose, model space, unit, outward
  std::vector<glm::u8vec4> joints;    // up to 4 joint indices per vertex (< kJointCount)
  std::vector<glm::vec4> weights;     // matching weights: >= 0, sum exactly 1 (to float
                                      // rounding), sorted descending, unused slots 0
                                      // (their joint index is then 0 and means nothing)
  std::vector<glm::u8vec4> colors;    // sRGB rgba8
  std::vector<uint32_t> indices;      // triangles, 3 per face, CCW front faces

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

// Level of detail of the procedural meshes. Every body part is a tube of rings:
// `segments` vertices around each ring, rings spaced along the part at
// `rings_per_metre`, each end closed by a rounded cap of max(2, segments / 4) rings
// shrinking to one pole vertex. So a part of length L metres has
//   rings(L) = max(2, ceil(L * rings_per_metre) + 1) + 2 * (max(2, segments / 4) - 1)
// rings, rings(L) * segments + 2 vertices and 2 * segments * rings(L) triangles.
// performer_mesh_size() evaluates the sum over the 9 parts exactly. For the default
// 1.70 m skeleton: segments 17 -> 5.2 k vertices, 32 (default) -> 18.8 k, 104 -> 200 k.
struct MeshDetail {
  int segments = 32;         // vertices around each ring, clamped to [6, 512]
  int rings_per_metre = 0;   // rings per metre along each part; <= 0 means
                             // 3 * segments; clamped to [8, 4096] (performer only)
};

struct MeshSize {
  size_t vertices = 0;
  size_t triangles = 0;
};

// Vertex and triangle counts build_performer_mesh(skeleton, detail) will produce.
MeshSize performer_mesh_size(const Skeleton& skeleton, const MeshDetail& detail = {});

// The smallest default-shaped detail (segments, rings 3 * segments) whose performer mesh
// has at least `vertices` vertices (clamped to what segments 6..512 reach).
MeshDetail performer_detail_for_vertices(const Skeleton& skeleton, size_t vertices);

// The performer in the skeleton's bind pose: torso (hips, waist, wider chest,
// shoulders), neck and head in one part; per side an arm (upper arm, forearm, flat
// hand), a thumb, a leg (thigh, shin) and a foot pointing forward (+Z) along the toe.
// Costume of a southern lion dancer: black long-sleeved top with red cuffs, red sash
// at the waist, gold trousers with red ankle cuffs, black shoes with white soles;
// skin-toned hands and face, black hair.
//
// Weights: every vertex takes the bone it lies on; across each joint the two adjacent
// bones blend with a smoothstep over a region around the joint (a few centimetres),
// and the shoulder top / buttocks blend toward the clavicle / hip. At most 4 influences
// (in practice at most 3), sorted descending, summing to 1. Every size scales with
// the skeleton's height; a height that is not > 0 gives an empty mesh.
SkinnedMesh build_performer_mesh(const Skeleton& skeleton, const MeshDetail& detail = {});

// The lion head, a rigid prop, in the lion-head frame of lion_head_frame(): origin
// midway between the dancer's palms, +Z forward (where the lion looks), +Y up, +X the
// dancer's left. About 0.65 m wide; the head shell's centre is 0.16 m above and 0.08 m
// behind the palms, the face and snout in front of them, so that, held in front of the
// face, it covers the dancer's head. Parts (each closed): a big rounded red
// head, a wide snout with a nose, a separate lower jaw hinged open ~30 degrees with the
// dark mouth between, white teeth, big white eyes with black pupils, green brows and
// ears, a single gold horn on the forehead above a silver mirror, a white fur trim
// around the face and a white beard under the jaw. Only `detail.segments` is used: it
// sets the tessellation of every part (segments 18 -> ~2.2 k vertices, 32 -> ~7.5 k).
Mesh build_lion_head_mesh(const MeshDetail& detail = {});

// A pole for the stage: a cylinder standing on the floor, origin at the centre of its
// base (y = 0), top disc at y = height. The side and the top disc have their own
// vertices (hard edge); the base is open (it stands on the floor). `segments` is
// clamped to [3, 1024]; radius and height must be > 0 (else an empty mesh).
Mesh build_pole_mesh(float radius, float height, int segments = 32,
                     glm::u8vec4 side_color = {178, 34, 34, 255},
                     glm::u8vec4 top_color = {96, 72, 52, 255});

// A floor at y = 0, normal +Y, centred on the origin, `half_extent` metres to each
// side, as a checkerboard of `cells` x `cells` squares (4 own vertices each, so the
// colours stay crisp). cells is clamped to [1, 1024]; half_extent must be > 0.
Mesh build_floor_grid(float half_extent, int cells = 20,
                      glm::u8vec4 color_a = {92, 92, 100, 255},
                      glm::u8vec4 color_b = {72, 72, 80, 255});

}  // namespace meihua
