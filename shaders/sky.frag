#version 450
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) in vec4 in_far;
layout(location = 0) out vec4 out_color;

void main() {
  vec3 dir = normalize(in_far.xyz / in_far.w - scene.camera_position.xyz);
  out_color = vec4(sky_color(dir), 1.0);
}
