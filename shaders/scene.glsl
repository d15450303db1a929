// Scene inputs and lighting shared by the scene shaders: the per-frame uniforms, the
// shadow map, and the shading model (hemisphere ambient + sun with PCF shadows + rim).
#ifndef MEIHUA_SCENE_GLSL
#define MEIHUA_SCENE_GLSL
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

layout(std140, set = 0, binding = kSceneUniformsBinding) uniform Scene { SceneUniforms scene; };
layout(set = 0, binding = kShadowMapBinding) uniform sampler2DShadow shadow_map;
layout(push_constant) uniform Draw { DrawPush draw; };
// Soft shadows (5 taps) or one tap: a specialisation constant, so each pipeline holds only
// its own path. (A branch on a uniform would not do: lavapipe runs both sides of it.)
layout(constant_id = kSoftShadowsConstant) const bool kSoftShadows = false;

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

// Where a surface point falls in the shadow map: xy in [0,1] texture space, z its depth
// from the sun. The light projection is orthographic, so this is affine in the position:
// vertex shaders compute it and the interpolated value is exact per fragment. The lookup
// is pushed along the normal by about a texel (no acne on lit faces).
vec3 shadow_coord(vec3 world_pos, vec3 normal) {
  float ndl = dot(normal, scene.sun_direction.xyz);
  vec3 p = world_pos + normal * (0.02 + 0.03 * (1.0 - clamp(ndl, 0.0, 1.0)));
  vec4 clip = scene.light_view_proj * vec4(p, 1.0);
  return vec3(clip.xy * 0.5 + 0.5, clip.z);
}

// 0 = fully in shadow, 1 = lit, from a shadow_coord(). One hardware 2x2 compare tap; with
// kSoftShadows (GPUs) four more around it for softer edges (lavapipe keeps the single tap:
// shadow taps are a large share of its fragment cost).
float sun_visibility(vec3 s) {
  if (any(lessThan(s.xy, vec2(0.0))) || any(greaterThan(s.xy, vec2(1.0))) || s.z >= 1.0) return 1.0;
  float v = texture(shadow_map, s);
  if (kSoftShadows) {
    float texel = scene.params.x;
    v += texture(shadow_map, vec3(s.xy + vec2(-1.5, -0.5) * texel, s.z));
    v += texture(shadow_map, vec3(s.xy + vec2(1.5, 0.5) * texel, s.z));
    v += texture(shadow_map, vec3(s.xy + vec2(-0.5, 1.5) * texel, s.z));
    v += texture(shadow_map, vec3(s.xy + vec2(0.5, -1.5) * texel, s.z));
    v /= 5.0;
  }
  return mix(1.0, v, scene.sun_color.w);
}

vec3 sky_color(vec3 dir) {
  float up = clamp(dir.y, -1.0, 1.0);
  vec3 c = mix(scene.sky_horizon.rgb, scene.sky_zenith.rgb, pow(clamp(up, 0.0, 1.0), 0.35));
  // Sun glow: a wide sun^8 and a tighter sun^64 halo, by squaring.
  float s = max(dot(dir, scene.sun_direction.xyz), 0.0);
  s *= s; s *= s; s *= s;
  float s8 = s;
  s *= s; s *= s; s *= s;
  c += scene.sun_color.rgb * (0.04 * s8 + 0.10 * s);
  if (up < 0.0) c = mix(scene.sky_horizon.rgb, scene.ground_color.rgb * 0.6, clamp(-up * 4.0, 0.0, 1.0));
  return c;
}

// Vertex g of a grid of cells.x x cells.y quads (6 vertices each, two triangles) over
// [0,1]^2, from gl_VertexIndex: the floor and the sky are drawn as such grids so their
// smooth terms are evaluated per vertex. Vertex 6k is the (0, 0) corner of cell k.
vec2 grid_vertex(int g, ivec2 cells) {
  const ivec2 corner[6] = ivec2[](ivec2(0, 0), ivec2(0, 1), ivec2(1, 1), ivec2(0, 0), ivec2(1, 1), ivec2(1, 0));
  int cell = g / 6;
  ivec2 c = ivec2(cell % cells.x, cell / cells.x) + corner[g % 6];
  return vec2(c) / vec2(cells);
}

// Distance haze toward the horizon colour, so the stage sits in its surroundings: the
// weight of the horizon colour at a point. Smooth in the position, so vertex shaders
// compute it and fragments interpolate it.
float haze_factor(vec3 world_pos) {
  float d = length(world_pos - scene.camera_position.xyz);
  return clamp(1.0 - exp(-max(d - 8.0, 0.0) * 0.018), 0.0, 0.85);
}

vec3 apply_haze(vec3 color, float haze) { return mix(color, scene.sky_horizon.rgb, haze); }

// Lit surfaces: `shadow` from shadow_coord() and `haze` from haze_factor() at this point.
vec3 shade(vec3 albedo, vec3 n, vec3 world_pos, vec3 shadow, float haze) {
  vec3 v = normalize(scene.camera_position.xyz - world_pos);
  vec3 l = scene.sun_direction.xyz;
  float ndl = max(dot(n, l), 0.0);
  float vis = ndl > 0.0 ? sun_visibility(shadow) : 0.0;
  float hemi = 0.5 + 0.5 * n.y;
  vec3 ambient = mix(scene.ground_color.rgb * 0.9, scene.sky_zenith.rgb * 1.1, hemi) * scene.params.z;
  vec3 h = normalize(l + v);
  float sp = max(dot(n, h), 0.0);
  sp *= sp; sp *= sp; sp *= sp; sp *= sp; sp *= sp;  // ^32
  float spec = sp * 0.25 * vis * ndl;
  float f = 1.0 - max(dot(n, v), 0.0);
  float rim = f * f * f * 0.25;
  vec3 c = albedo * (ambient + scene.sun_color.rgb * ndl * vis) + scene.sun_color.rgb * spec +
           scene.sky_horizon.rgb * rim * (0.4 + 0.6 * hemi);
  return apply_haze(c, haze);
}

// The floor: diffuse + ambient only (it covers most pixels; no highlights to show).
// `vis` from sun_visibility(), or 1 where no shadow can fall.
vec3 shade_floor(vec3 albedo, float vis, float haze) {
  float ndl = max(scene.sun_direction.y, 0.0);
  vec3 ambient = scene.sky_zenith.rgb * 1.1 * scene.params.z;
  return apply_haze(albedo * (ambient + scene.sun_color.rgb * ndl * vis), haze);
}

#endif
