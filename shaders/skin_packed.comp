#version 450
// Packed GPU skinning: what the renderer uses. The layout is the fast one on lavapipe
// (docs/lavapipe.md): two 16-byte loads per vertex with the joints and weights packed in their
// .w, the palette as 3x4 rows in a texel buffer, a 16-byte output with a 10-bit normal,
// workgroups of 256. Weights are unorm8, so positions differ from the float path by the
// weight quantisation only (the CPU reference with the same weights agrees to 1e-5).
//
// What made it faster on lavapipe (A/B measured; the figures are in docs/benchmarks.md): reading the
// vertices through a uniform texel buffer (a vector gather; a storage-buffer load is a
// per-lane loop), a do-while loop over the weights that ends when the remaining ones are
// zero (an `if` runs both sides under a mask, a loop stops once no lane needs another
// turn; in the performer mesh 61% of vertices have one weight, 39% two, and neighbouring
// lanes agree), the LBS normal not normalised (the draw normalises: mesh.vert,
// mesh.frag), and the output written as one uvec4.
#extension GL_GOOGLE_include_directive : require
#include "shared.h"
#include "dq.glsl"

layout(local_size_x = kSkinGroupSize) in;
// The method is a specialisation constant (one pipeline each), so each pipeline holds
// only its own path: measurably faster on lavapipe than a branch on a push constant.
layout(constant_id = kSkinMethodConstant) const uint kMethod = kSkinLbs;
// true: the vertices are read through the texel view of the input buffer, false: as the
// storage buffer (for meshes beyond the device's maxTexelBufferElements / 2).
layout(constant_id = kSkinTexelInputConstant) const bool kTexelInput = true;

layout(std430, binding = kSkinInputBinding) readonly buffer Input { SkinVertexPacked vertices_in[]; };
layout(std430, binding = kSkinOutputBinding) writeonly buffer Output { uvec4 vertices_out[]; };  // DrawVertex bits
layout(binding = kSkinPaletteBinding) uniform samplerBuffer palette;
layout(binding = kSkinVertexTexelBinding) uniform usamplerBuffer vertex_texels;  // RGBA32UI, 2 per vertex
layout(push_constant) uniform Push { SkinPush push; };

// |n| <= 1 (clamped otherwise), signed 10:10:10 with round to nearest.
uint pack_snorm10(vec3 n) {
  ivec3 q = ivec3(round(clamp(n, -1.0, 1.0) * 511.0));
  uvec3 u = uvec3(q) & 1023u;
  return u.x | (u.y << 10) | (u.z << 20);
}

void main() {
  uint i = gl_GlobalInvocationID.x;
  if (i >= push.vertex_count) return;
  uvec4 a, b;
  if (kTexelInput) {
    a = texelFetch(vertex_texels, int(2u * i));
    b = texelFetch(vertex_texels, int(2u * i + 1u));
  } else {
    a = vertices_in[i].position_joints;
    b = vertices_in[i].normal_weights;
  }
  vec3 p = uintBitsToFloat(a.xyz);
  vec3 n = uintBitsToFloat(b.xyz);
  // Joint k while any weight from k on is non-zero (at least the first). The loop is
  // do-while on purpose: lavapipe runs a loop body at least once, masked, before it can
  // see that no lane needs it, so a joint peeled off in front of a while loop is paid
  // twice by the many one-weight vertices.
  uint joints = a.w, weights = b.w;
  vec3 po, no;
  if (kMethod == kSkinLbs) {
    vec4 r0 = vec4(0.0), r1 = vec4(0.0), r2 = vec4(0.0);
    do {
      int base = int(joints & 255u) * 3;
      float wk = float(weights & 255u) * (1.0 / 255.0);
      r0 += texelFetch(palette, base) * wk;
      r1 += texelFetch(palette, base + 1) * wk;
      r2 += texelFetch(palette, base + 2) * wk;
      joints >>= 8;
      weights >>= 8;
    } while (weights != 0u);
    vec4 ph = vec4(p, 1.0);
    po = vec3(dot(r0, ph), dot(r1, ph), dot(r2, ph));
    // Not normalised: the blended 3x3 times n (length <= 1 for rigid joints).
    no = vec3(dot(r0.xyz, n), dot(r1.xyz, n), dot(r2.xyz, n));
  } else {
    int dq_base = int(push.joint_count) * 3;
    vec4 q0 = vec4(0.0), real = vec4(0.0), dual = vec4(0.0);
    bool first = true;
    do {
      int t = dq_base + 2 * int(joints & 255u);
      vec4 r = texelFetch(palette, t);
      q0 = first ? r : q0;  // each joint joins the hemisphere of the first one
      first = false;
      float wk = float(weights & 255u) * (1.0 / 255.0);
      wk = dot(r, q0) < 0.0 ? -wk : wk;
      real += wk * r;
      dual += wk * texelFetch(palette, t + 1);
      joints >>= 8;
      weights >>= 8;
    } while (weights != 0u);
    dq_apply_unit_normal(real, dual, p, n, po, no);
  }
  vertices_out[i] = uvec4(floatBitsToUint(po), pack_snorm10(no));
}
