#version 450
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) in vec3 in_world;
layout(location = 1) in vec4 in_shadow_haze;
layout(location = 2) in float in_fade;
layout(location = 0) out vec4 out_color;

// Whether this pipeline draws the stage part of the floor - the rectangle where shadows
// can fall, which holds the whole mat - with shadow lookups and the mat, or the plain
// floor around it: a specialisation constant, as a branch would cost both sides.
layout(constant_id = kFloorShadowsConstant) const bool kFloorShadows = true;

// Anti-aliased line mask for a grid of `spacing` metres, `width` in pixels.
float grid_line(vec2 p, float spacing, float width) {
  vec2 g = p / spacing;
  vec2 d = abs(fract(g - 0.5) - 0.5) / max(fwidth(g), vec2(1e-4));
  return 1.0 - clamp(min(d.x, d.y) - width * 0.5 + 0.5, 0.0, 1.0);
}

void main() {
  vec2 p = in_world.xz;
  vec3 albedo = scene.ground_color.rgb * (1.0 - 0.12 * grid_line(p, 1.0, 1.2));
  float vis = 1.0;
  if (kFloorShadows) {  // a specialisation constant: uniform, so fwidth() is defined here
    // The stage mat: draw.model[3].xz is its centre, draw.tint.xy its half size (metres).
    vec2 centre = draw.model[3].xz;
    vec2 half_size = draw.tint.xy;
    vec2 q = abs(p - centre) - half_size;
    float outside = length(max(q, 0.0)) + min(max(q.x, q.y), 0.0);
    float fw = max(fwidth(outside), 1e-4);
    float on_mat = 1.0 - smoothstep(-fw, fw, outside);
    float border = (1.0 - smoothstep(-fw, fw, abs(outside + 0.06) - 0.04)) * on_mat;
    vec3 mat_c = vec3(0.20, 0.018, 0.015) * (1.0 - 0.25 * grid_line(p - centre, 0.5, 1.0));
    albedo = mix(mix(albedo, mat_c, on_mat), vec3(0.65, 0.45, 0.08), border);
    vis = sun_visibility(in_shadow_haze.xyz);
  }
  vec3 c = shade_floor(albedo, vis, in_shadow_haze.w);
  // Fade the floor's far edge into the horizon.
  out_color = vec4(mix(c, scene.sky_horizon.rgb, in_fade), 1.0);
}
