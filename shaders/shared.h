// meihua GPU layouts, declared once: included by the GLSL shaders (#include "shared.h",
// GL_GOOGLE_include_directive) and by C++ (src/render/gpu_layout.h, which checks every
// size and offset with static_assert). std430 rules: a vec3 followed by a scalar packs
// into 16 bytes; mat4 is 64 bytes, column-major.
#ifndef MEIHUA_SHADERS_SHARED_H
#define MEIHUA_SHADERS_SHARED_H

#ifdef __cplusplus
#include <glm/glm.hpp>
#include <cstdint>
namespace meihua::gpu {
using vec2 = glm::vec2;
using vec3 = glm::vec3;
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
using uint = uint32_t;
#define MEIHUA_CONST constexpr uint32_t
#else
#define MEIHUA_CONST const uint
#endif

MEIHUA_CONST kSkinLbs = 0u;  // SkinPush.mode: linear blend skinning
MEIHUA_CONST kSkinDqs = 1u;  //                dual-quaternion skinning
MEIHUA_CONST kSkinGroupSize = 256u;  // local_size_x of both skinning shaders

// ---- binding numbers, vertex locations, specialisation constant ids ------------------
// Written here once and used by the shaders' layout qualifiers and by the C++ that
// creates the matching descriptor sets, vertex input state and specialisation entries.
// Skinning passes, descriptor set 0 (skin_exact.comp, skin_packed.comp):
MEIHUA_CONST kSkinInputBinding = 0u;         // bind-pose vertices, storage buffer
MEIHUA_CONST kSkinOutputBinding = 1u;        // skinned vertices, storage buffer
MEIHUA_CONST kSkinPaletteBinding = 2u;       // exact: mat4 storage buffer; packed: RGBA32F texel buffer
MEIHUA_CONST kSkinDualQuatBinding = 3u;      // exact only: dual quaternions, storage buffer
MEIHUA_CONST kSkinVertexTexelBinding = 3u;   // packed only: RGBA32UI texel view of the input
MEIHUA_CONST kSkinMethodConstant = 0u;       // constant_id: kSkinLbs or kSkinDqs
MEIHUA_CONST kSkinTexelInputConstant = 1u;   // constant_id (packed): read the input through the texel view
// Scene drawing, descriptor set 0 (scene.glsl):
MEIHUA_CONST kSceneUniformsBinding = 0u;     // SceneUniforms, uniform buffer
MEIHUA_CONST kShadowMapBinding = 1u;         // the shadow map, combined image sampler
MEIHUA_CONST kSoftShadowsConstant = 0u;      // constant_id (fragment): 5-tap PCF
MEIHUA_CONST kFloorShadowsConstant = 1u;     // constant_id (floor.frag): shadows on the floor
// Vertex input of mesh.vert and shadow.vert:
MEIHUA_CONST kDrawVertexStream = 0u;         // vertex buffer binding: DrawVertex
MEIHUA_CONST kColorStream = 1u;              // vertex buffer binding: rgba8 colour
MEIHUA_CONST kPositionLocation = 0u;         // DrawVertex.position
MEIHUA_CONST kNormalLocation = 1u;           // DrawVertex.normal (snorm 10:10:10)
MEIHUA_CONST kColorLocation = 2u;            // the colour stream
MEIHUA_CONST kSkyCells = 24u;    // the sky as kSkyCells^2 quads over the screen (sky.vert)

// ---- exact skinning path (float in, float out; the 1e-5 reference check) ---------
// Bind-pose input, one per vertex.
struct SkinVertexExact {
  vec4 position;  // xyz model space, w = 1
  vec4 normal;    // xyz unit, w = 0
  uvec4 joints;   // joint indices
  vec4 weights;   // sum 1
};
// Skinned output, one per vertex.
struct SkinnedVertexExact {
  vec4 position;  // xyz world, w = 1
  vec4 normal;    // xyz unit, w = 0
};

// ---- packed skinning path (what the renderer draws; fast on lavapipe) ----------------
// position_joints: xyz = float bits of the bind position, w = 4 joint indices, 8 bits
//                  each (joint 0 in the low byte).
// normal_weights:  xyz = float bits of the bind normal, w = 4 weights as unorm8 (low
//                  byte first) that sum to exactly 255. Slots after the last non-zero
//                  weight are skipped (their joints are not read).
// The shader reads the vertices through an RGBA32UI uniform texel view of the same buffer
// (2 texels per vertex), or as a storage buffer when the mesh has more than
// maxTexelBufferElements / 2 vertices.
// The palette is a uniform texel buffer of RGBA32F: LBS reads texels 3j..3j+2 (rows of
// the 3x4 affine skinning matrix of joint j); DQS reads texels 3J+2j (real part, xyzw)
// and 3J+2j+1 (dual part) where J = SkinPush.joint_count.
// Output normal (DrawVertex.normal): LBS writes the blended 3x3 times the bind normal,
// not normalised (length <= 1 for rigid joints, clamped to [-1, 1] per component); DQS
// writes the bind normal turned by the normalised real part (unit). The draw normalises.
struct SkinVertexPacked {
  uvec4 position_joints;
  uvec4 normal_weights;
};
// What the draw reads: position and the normal as signed 10:10:10:2
// (VK_FORMAT_A2B10G10R10_SNORM_PACK32: x in bits 0-9). 16 bytes.
struct DrawVertex {
  vec3 position;  // world space, metres
  uint normal;    // packed snorm 10:10:10
};

struct SkinPush {
  uint vertex_count;
  uint joint_count;
  uint mode;       // kSkinLbs or kSkinDqs (informational: the pipeline is specialised on it)
  uint padding;
};

// ---- scene drawing ---------------------------------------------------------------------
struct SceneUniforms {
  mat4 view_proj;        // world -> clip (camera)
  mat4 light_view_proj;  // world -> shadow clip ([0,1] depth, xy in [-1,1])
  mat4 inv_view_proj;    // clip -> world (sky rays)
  vec4 camera_position;  // xyz world
  vec4 sun_direction;    // xyz unit, points from the scene toward the sun
  vec4 sun_color;        // rgb linear radiance, w = shadow strength [0,1]
  vec4 sky_zenith;       // rgb linear
  vec4 sky_horizon;      // rgb linear
  vec4 ground_color;     // rgb linear (floor base colour), w = floor radius, metres
  vec4 highlight;        // xyz world point, w = radius (0: none)
  vec4 params;           // x = shadow texel size (1/size), y = time seconds, z = ambient, w = 1: 5-tap PCF (informational: pipelines are specialised on it)
};

// Per draw. 80 bytes (the limit is 128).
struct DrawPush {
  mat4 model;      // object -> world
  vec4 tint;       // rgb multiplies the vertex colour; w: 0 lit, 1 unlit (lines, markers)
};

#ifdef __cplusplus
}  // namespace meihua::gpu
#endif
#undef MEIHUA_CONST
#endif
