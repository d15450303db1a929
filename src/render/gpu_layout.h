// meihua render: the GPU layouts of shaders/shared.h seen from C++, with their sizes and
// offsets checked against std430/std140 here, so a change on one side cannot silently
// shift the other.
#pragma once

#include "shared.h"

#include <cstddef>

namespace meihua::gpu {

static_assert(sizeof(SkinVertexExact) == 64);
static_assert(offsetof(SkinVertexExact, normal) == 16);
static_assert(offsetof(SkinVertexExact, joints) == 32);
static_assert(offsetof(SkinVertexExact, weights) == 48);
static_assert(sizeof(SkinnedVertexExact) == 32);
static_assert(offsetof(SkinnedVertexExact, normal) == 16);

static_assert(sizeof(SkinVertexPacked) == 32);
static_assert(offsetof(SkinVertexPacked, normal_weights) == 16);
static_assert(sizeof(DrawVertex) == 16);
static_assert(offsetof(DrawVertex, normal) == 12);

static_assert(sizeof(SkinPush) == 16);
static_assert(offsetof(SkinPush, mode) == 8);

static_assert(sizeof(SceneUniforms) == 3 * 64 + 8 * 16);
static_assert(offsetof(SceneUniforms, light_view_proj) == 64);
static_assert(offsetof(SceneUniforms, inv_view_proj) == 128);
static_assert(offsetof(SceneUniforms, camera_position) == 192);
static_assert(offsetof(SceneUniforms, sun_direction) == 208);
static_assert(offsetof(SceneUniforms, highlight) == 288);
static_assert(offsetof(SceneUniforms, params) == 304);

static_assert(sizeof(DrawPush) == 80);
static_assert(offsetof(DrawPush, tint) == 64);
static_assert(sizeof(DrawPush) <= 128, "push constants: 128 bytes is the guaranteed minimum");

// Packs a unit vector as signed 10:10:10 (x in bits 0-9), as DrawVertex.normal.
inline uint pack_snorm10(const glm::vec3& n) {
  auto q = [](float v) {
    const float c = v < -1.0f ? -1.0f : (v > 1.0f ? 1.0f : v);
    const int i = static_cast<int>(c * 511.0f + (c >= 0.0f ? 0.5f : -0.5f));
    return static_cast<uint>(i) & 1023u;
  };
  return q(n.x) | (q(n.y) << 10) | (q(n.z) << 20);
}

inline glm::vec3 unpack_snorm10(uint v) {
  auto f = [](uint bits) {
    int i = static_cast<int>(bits & 1023u);
    if (i >= 512) i -= 1024;
    const float x = static_cast<float>(i) / 511.0f;
    return x < -1.0f ? -1.0f : x;
  };
  return {f(v), f(v >> 10), f(v >> 20)};
}

// The numbers of shared.h as the C++ side relies on them.
static_assert(kSkinInputBinding != kSkinOutputBinding && kSkinPaletteBinding != kSkinInputBinding &&
                  kSkinPaletteBinding != kSkinOutputBinding && kSkinDualQuatBinding != kSkinPaletteBinding &&
                  kSkinVertexTexelBinding != kSkinPaletteBinding,
              "skinning bindings must be distinct within each path");
static_assert(kSkinInputBinding < 4 && kSkinOutputBinding < 4 && kSkinPaletteBinding < 4 && kSkinDualQuatBinding < 4 &&
                  kSkinVertexTexelBinding < 4,
              "createSkinningPass keeps one buffer info per binding in an array of 4");
static_assert(kSkinMethodConstant != kSkinTexelInputConstant && kSoftShadowsConstant != kFloorShadowsConstant,
              "specialisation constant ids must be distinct within a pipeline");
static_assert(kColorStream == kDrawVertexStream + 1,
              "the scene binds the DrawVertex and colour streams with one vkCmdBindVertexBuffers call");
static_assert(kPositionLocation != kNormalLocation && kNormalLocation != kColorLocation &&
                  kPositionLocation != kColorLocation,
              "vertex locations must be distinct");

}  // namespace meihua::gpu
