#version 450
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec3 in_normal;
layout(location = 2) in vec3 in_color;
layout(location = 3) in vec4 in_shadow_haze;
layout(location = 0) out vec4 out_color;

void main() {
  if (draw.tint.w > 0.5) {
    out_color = vec4(in_color, 1.0);
    return;
  }
  vec3 n = normalize(in_normal);
  if (!gl_FrontFacing) n = -n;
  out_color = vec4(shade(in_color, n, in_world, in_shadow_haze.xyz, in_shadow_haze.w), 1.0);
}
