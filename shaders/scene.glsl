// Scene inputs and lighting shared by the scene shaders: the per-frame uniforms, the
// shadow map, and the shading model (hemisphere ambient + sun with PCF shadows + rim).
#ifndef MEIHUA_SCENE_GLSL
#define MEIHUA_SCENE_GLSL
#extension GL_GOOGLE_include_directive : require
#include "shared.h"

layout(std140, set = 0, binding = 0) uniform Scene { SceneUniforms scene; };
layout(set = 0, binding = 1) uniform sampler2DShadow shadow_map;
layout(push_constant) uniform Draw { DrawPush draw; };

vec3 srgb_to_linear(vec3 c) {
  return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), step(0.04045, c));
}

// 0 = fully in shadow, 1 = lit. 5 taps of the hardware 2x2 compare (a 4x4 footprint).
float sun_visibility(vec3 world_pos, vec3 normal) {
  float ndl = dot(normal, scene.sun_direction.xyz);
  // Push the lookup along the normal by about a texel: no acne on lit faces.
  vec3 p = world_pos + normal * (0.02 + 0.03 * (1.0 - clamp(ndl, 0.0, 1.0)));
  vec4 clip = scene.light_view_proj * vec4(p, 1.0);
  vec3 s = clip.xyz / clip.w;
  vec2 uv = s.xy * 0.5 + 0.5;
  if (any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0))) || s.z >= 1.0) return 1.0;
  float v = texture(shadow_map, vec3(uv, s.z));
  if (scene.params.w > 0.5) {
    // GPUs: four more taps for softer edges (lavapipe keeps the single 2x2 tap: it is
    // most of the fragment cost there).
    float texel = scene.params.x;
    v += texture(shadow_map, vec3(uv + vec2(-1.5, -0.5) * texel, s.z));
    v += texture(shadow_map, vec3(uv + vec2(1.5, 0.5) * texel, s.z));
    v += texture(shadow_map, vec3(uv + vec2(-0.5, 1.5) * texel, s.z));
    v += texture(shadow_map, vec3(uv + vec2(0.5, -1.5) * texel, s.z));
    v /= 5.0;
  }
  return mix(1.0, v, scene.sun_color.w);
}

vec3 sky_color(vec3 dir) {
  float up = clamp(dir.y, -1.0, 1.0);
  vec3 c = mix(scene.sky_horizon.rgb, scene.sky_zenith.rgb, pow(clamp(up, 0.0, 1.0), 0.35));
  // Sun glow ~ sun^8 and disc ~ sun^512, by squaring (pow is costly per pixel on lavapipe).
  float s2 = max(dot(dir, scene.sun_direction.xyz), 0.0);
  s2 *= s2; s2 *= s2; s2 *= s2;
  float s8 = s2;
  s2 *= s2; s2 *= s2; s2 *= s2; s2 *= s2; s2 *= s2; s2 *= s2;
  c += scene.sun_color.rgb * (0.04 * s8 + 0.35 * s2);
  if (up < 0.0) c = mix(scene.sky_horizon.rgb, scene.ground_color.rgb * 0.6, clamp(-up * 4.0, 0.0, 1.0));
  return c;
}

// Distance haze toward the horizon colour, so the stage sits in its surroundings.
vec3 apply_haze(vec3 color, vec3 world_pos) {
  float d = length(world_pos - scene.camera_position.xyz);
  float h = 1.0 - exp(-max(d - 8.0, 0.0) * 0.018);
  return mix(color, scene.sky_horizon.rgb, clamp(h, 0.0, 0.85));
}

vec3 shade(vec3 albedo, vec3 n, vec3 world_pos) {
  vec3 v = normalize(scene.camera_position.xyz - world_pos);
  vec3 l = scene.sun_direction.xyz;
  float ndl = max(dot(n, l), 0.0);
  float vis = ndl > 0.0 ? sun_visibility(world_pos, n) : 0.0;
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
  return apply_haze(c, world_pos);
}

// The floor: diffuse + ambient only (it covers most pixels; no highlights to show).
vec3 shade_floor(vec3 albedo, vec3 world_pos) {
  float ndl = max(scene.sun_direction.y, 0.0);
  float vis = ndl > 0.0 ? sun_visibility(world_pos, vec3(0.0, 1.0, 0.0)) : 0.0;
  vec3 ambient = scene.sky_zenith.rgb * 1.1 * scene.params.z;
  return apply_haze(albedo * (ambient + scene.sun_color.rgb * ndl * vis), world_pos);
}

#endif
