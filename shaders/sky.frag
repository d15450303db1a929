#version 450
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) in vec2 in_ndc;
layout(location = 0) out vec4 out_color;

void main() {
  vec4 a = scene.inv_view_proj * vec4(in_ndc, 0.0, 1.0);
  vec4 b = scene.inv_view_proj * vec4(in_ndc, 1.0, 1.0);
  vec3 dir = normalize(b.xyz / b.w - a.xyz / a.w);
  out_color = vec4(sky_color(dir), 1.0);
}
