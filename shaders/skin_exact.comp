#version 450
// Exact GPU skinning (float in, float out): the path checked against the CPU reference
// to 1e-5. LBS: p' = sum w_i M_i p. DQS: blend the joints' dual quaternions (each made
// to share the hemisphere of the vertex's first joint), normalise, apply.
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "dq.glsl"

layout(local_size_x = kSkinGroupSize) in;
// The method is a specialisation constant (one pipeline each), so each pipeline holds
// only its own path: measurably faster on lavapipe than a branch on a push constant.
layout(constant_id = kSkinMethodConstant) const uint kMethod = kSkinLbs;

layout(std430, binding = kSkinInputBinding) readonly buffer Input { SkinVertexExact vertices_in[]; };
layout(std430, binding = kSkinOutputBinding) writeonly buffer Output { SkinnedVertexExact vertices_out[]; };
layout(std430, binding = kSkinPaletteBinding) readonly buffer Palette { mat4 palette[]; };
layout(std430, binding = kSkinDualQuatBinding) readonly buffer DualQuats { vec4 dual_quats[]; };  // 2 per joint
layout(push_constant) uniform Push { SkinPush push; };

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.vertex_count) return;
  SkinVertexExact v = vertices_in[i];
  vec3 p = v.position.xyz;
  vec3 n = v.normal.xyz;
  vec3 po, no;
  if (kMethod == kSkinLbs) {
    mat4 m = palette[v.joints.x] * v.weights.x + palette[v.joints.y] * v.weights.y +
             palette[v.joints.z] * v.weights.z + palette[v.joints.w] * v.weights.w;
    po = (m * vec4(p, 1.0)).xyz;
    no = normalize(mat3(m) * n);
  } else {
    vec4 r0 = dual_quats[2 * v.joints.x];
    vec4 real = vec4(0.0), dual = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
      uint j = v.joints[k];
      vec4 r = dual_quats[2 * j];
      vec4 d = dual_quats[2 * j + 1];
      float w = v.weights[k] * (dot(r, r0) < 0.0 ? -1.0 : 1.0);
      real += w * r;
      dual += w * d;
    }
    dq_apply(real, dual, p, n, po, no);
  }
  vertices_out[i].position = vec4(po, 1.0);
  vertices_out[i].normal = vec4(no, 0.0);
}
