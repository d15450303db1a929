#version 450
// Packed GPU skinning: what the renderer uses. The layout is the fast one on lavapipe
// (PLATFORM.md): two vec4-sized loads per vertex with the joints and weights packed in
// their .w, the palette as 3x4 rows in a texel buffer, a 16-byte output with a 10-bit
// normal, workgroups of 256. Weights are unorm8, so positions differ from the float path
// by the weight quantisation only (the CPU reference with the same weights agrees to 1e-5).
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "dq.glsl"

layout(local_size_x = 256) in;
// The method is a specialisation constant (one pipeline each), so each pipeline holds
// only its own path: measurably faster on lavapipe than a branch on a push constant.
layout(constant_id = 0) const uint kMethod = kSkinLbs;

layout(std430, binding = 0) readonly buffer Input { SkinVertexPacked vertices_in[]; };
layout(std430, binding = 1) writeonly buffer Output { DrawVertex vertices_out[]; };
layout(binding = 2) uniform samplerBuffer palette;
layout(push_constant) uniform Push { SkinPush push; };

uint pack_snorm10(vec3 n) {
  ivec3 q = ivec3(round(clamp(n, -1.0, 1.0) * 511.0));
  uvec3 u = uvec3(q) & 1023u;
  return u.x | (u.y << 10) | (u.z << 20);
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.vertex_count) return;
  uvec4 a = vertices_in[i].position_joints;
  uvec4 b = vertices_in[i].normal_weights;
  vec3 p = uintBitsToFloat(a.xyz);
  vec3 n = uintBitsToFloat(b.xyz);
  uvec4 j = (uvec4(a.w) >> uvec4(0, 8, 16, 24)) & 255u;
  vec4 w = vec4((uvec4(b.w) >> uvec4(0, 8, 16, 24)) & 255u) * (1.0 / 255.0);
  vec3 po, no;
  if (kMethod == kSkinLbs) {
    int base0 = int(j.x) * 3, base1 = int(j.y) * 3, base2 = int(j.z) * 3, base3 = int(j.w) * 3;
    vec4 r0 = texelFetch(palette, base0) * w.x + texelFetch(palette, base1) * w.y +
              texelFetch(palette, base2) * w.z + texelFetch(palette, base3) * w.w;
    vec4 r1 = texelFetch(palette, base0 + 1) * w.x + texelFetch(palette, base1 + 1) * w.y +
              texelFetch(palette, base2 + 1) * w.z + texelFetch(palette, base3 + 1) * w.w;
    vec4 r2 = texelFetch(palette, base0 + 2) * w.x + texelFetch(palette, base1 + 2) * w.y +
              texelFetch(palette, base2 + 2) * w.z + texelFetch(palette, base3 + 2) * w.w;
    vec4 ph = vec4(p, 1.0);
    po = vec3(dot(r0, ph), dot(r1, ph), dot(r2, ph));
    no = normalize(vec3(dot(r0.xyz, n), dot(r1.xyz, n), dot(r2.xyz, n)));
  } else {
    int dq_base = int(push.joint_count) * 3;
    vec4 q0 = texelFetch(palette, dq_base + 2 * int(j.x));
    vec4 real = vec4(0.0), dual = vec4(0.0);
    for (int k = 0; k < 4; ++k) {
      int t = dq_base + 2 * int(j[k]);
      vec4 r = texelFetch(palette, t);
      float wk = w[k] * (dot(r, q0) < 0.0 ? -1.0 : 1.0);
      real += wk * r;
      dual += wk * texelFetch(palette, t + 1);
    }
    dq_apply(real, dual, p, n, po, no);
  }
  vertices_out[i].position = po;
  vertices_out[i].normal = pack_snorm10(no);
}
