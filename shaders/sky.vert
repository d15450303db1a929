#version 450
// The sky: a grid of kSkyCells x kSkyCells quads over the screen at the far plane (6 * kSkyCells^2
// vertices from gl_VertexIndex). The sky colour is smooth in the view direction, so it is
// evaluated here per vertex and interpolated; sky.frag only writes it. (The sun's disc is
// too small for a vertex grid and is left out: the glow shows where the sun is.)
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) out vec3 out_color;

void main() {
  vec2 ndc = grid_vertex(gl_VertexIndex, int(kSkyCells)) * 2.0 - 1.0;
  vec4 far = scene.inv_view_proj * vec4(ndc, 1.0, 1.0);
  out_color = sky_color(normalize(far.xyz / far.w - scene.camera_position.xyz));
  gl_Position = vec4(ndc, 1.0, 1.0);
}
