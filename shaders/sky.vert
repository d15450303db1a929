#version 450
// The sky: a grid of kSkyCells x kSkyCells quads over the screen at the far plane (6 * kSkyCells^2
// vertices from gl_VertexIndex). The sky colour is smooth in the view direction, so it is
// evaluated here per vertex and interpolated; sky.frag only writes it. (The sun's disc is
// too small for a vertex grid and is left out: the glow shows where the sun is.)
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) out vec3 out_color;

// Whether the view ray through `ndc` meets the floor square inside its fade-out edge.
bool on_floor(vec2 ndc) {
  vec4 far = scene.inv_view_proj * vec4(ndc, 1.0, 1.0);
  vec3 eye = scene.camera_position.xyz;
  vec3 d = far.xyz / far.w - eye;
  if (d.y >= 0.0 || eye.y <= 0.0) return false;
  vec2 hit = eye.xz - d.xz * (eye.y / d.y);
  return all(lessThan(abs(hit), vec2(scene.ground_color.w * 0.99)));
}

void main() {
  const ivec2 cells = ivec2(int(kSkyCells));
  vec2 ndc = grid_vertex(gl_VertexIndex, cells) * 2.0 - 1.0;
  vec4 far = scene.inv_view_proj * vec4(ndc, 1.0, 1.0);
  out_color = sky_color(normalize(far.xyz / far.w - scene.camera_position.xyz));
  gl_Position = vec4(ndc, 1.0, 1.0);
  // A cell whose four corner rays all meet the floor is hidden by it (the rays through the
  // cell meet the plane inside the convex hull of the corners' hits, inside the square):
  // collapse it, so the rasteriser does not depth-test its pixels for nothing.
  vec2 c0 = grid_vertex(gl_VertexIndex / 6 * 6, cells) * 2.0 - 1.0;
  float step = 2.0 / float(kSkyCells);
  if (on_floor(c0) && on_floor(c0 + vec2(step, 0.0)) && on_floor(c0 + vec2(0.0, step)) && on_floor(c0 + vec2(step))) {
    gl_Position = vec4(0.0, 0.0, 2.0, 1.0);  // every vertex of the cell: zero area, beyond the far plane
  }
}
