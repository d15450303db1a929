#version 450
// The stage floor: a square of half-size ground_color.w metres at y = 0 (two triangles
// from gl_VertexIndex); floor.frag draws the boards, the mat under the poles and shadows.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) out vec3 out_world;

void main() {
  const vec2 corners[6] = vec2[](vec2(-1, -1), vec2(-1, 1), vec2(1, 1), vec2(-1, -1), vec2(1, 1), vec2(1, -1));
  vec2 c = corners[gl_VertexIndex] * scene.ground_color.w;
  out_world = vec3(c.x, 0.0, c.y);
  gl_Position = scene.view_proj * vec4(out_world, 1.0);
}
