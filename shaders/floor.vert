#version 450
// The stage floor at y = 0: one rectangle of it per draw, as a grid of cells from
// gl_VertexIndex (6 vertices a cell), so that the haze, the far-edge fade and the
// shadow-map coordinate are computed here, per vertex, rather than per pixel. The
// renderer draws the floor as the rectangle where shadows can fall (with the shadowed
// pipeline) and four rectangles around it (without). DrawPush as the floor reads it:
// model[0] = the rectangle (min x, min z, max x, max z), model[1].xy = cells along x and z,
// model[3].xz = the mat's centre and tint.xy its half size (for floor.frag).
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) out vec3 out_world;
layout(location = 1) out vec4 out_shadow_haze;  // xyz shadow_coord(), w haze_factor()
layout(location = 2) out float out_fade;        // weight of the horizon colour at the edge

void main() {
  vec2 f = grid_vertex(gl_VertexIndex, max(ivec2(draw.model[1].xy), ivec2(1)));
  vec4 rect = draw.model[0];
  vec2 c = mix(rect.xy, rect.zw, f);
  out_world = vec3(c.x, 0.0, c.y);
  out_shadow_haze = vec4(shadow_coord(out_world, vec3(0.0, 1.0, 0.0)), haze_factor(out_world));
  out_fade = smoothstep(0.35, 1.0, length(c) / scene.ground_color.w);
  gl_Position = scene.view_proj * vec4(out_world, 1.0);
}
