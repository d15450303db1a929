#version 450
// Lit (or unlit, tint.w = 1) geometry: the skinned performer, the lion head, the poles,
// jump-arc ribbons and markers. Vertex: DrawVertex (position + 10-bit normal) + sRGB colour.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = kPositionLocation) in vec3 in_position;
layout(location = kNormalLocation) in uint in_normal;
layout(location = kColorLocation) in vec4 in_color;

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec3 out_normal;
layout(location = 2) out vec3 out_color;
layout(location = 3) out vec4 out_shadow_haze;  // xyz shadow_coord(), w haze_factor()

vec3 unpack_snorm10(uint v) {
  ivec3 q = ivec3(v << 22, v << 12, v << 2) >> 22;  // sign-extend each 10-bit field
  return max(vec3(q) / 511.0, -1.0);
}

void main() {
  vec4 world = draw.model * vec4(in_position, 1.0);
  out_world = world.xyz;
  out_normal = mat3(draw.model) * unpack_snorm10(in_normal);
  out_shadow_haze = vec4(shadow_coord(world.xyz, normalize(out_normal)), haze_factor(world.xyz));
  out_color = srgb_to_linear(in_color.rgb) * draw.tint.rgb;
  gl_Position = scene.view_proj * world;
}
