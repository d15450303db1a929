// Dual quaternions (xyz = vector part, w = scalar): apply a blended, not yet normalised
// dual quaternion (real, dual) to a point and a normal. Shared by both skinning shaders.
#ifndef MEIHUA_DQ_GLSL
#define MEIHUA_DQ_GLSL

vec3 quat_rotate(vec4 q, vec3 v) {
  vec3 t = 2.0 * cross(q.xyz, v);
  return v + q.w * t + cross(q.xyz, t);
}

void dq_apply(vec4 real, vec4 dual, vec3 p, vec3 n, out vec3 p_out, out vec3 n_out) {
  float inv_len = 1.0 / length(real);
  real *= inv_len;
  dual *= inv_len;
  // translation t = 2 * dual * conj(real), vector part
  vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
  p_out = quat_rotate(real, p) + t;
  n_out = normalize(quat_rotate(real, n));
}

// As dq_apply, for the packed path: 1/|real| by inversesqrt and the normal not
// renormalised (a unit quaternion turns a unit normal into one, to float rounding).
void dq_apply_unit_normal(vec4 real, vec4 dual, vec3 p, vec3 n, out vec3 p_out, out vec3 n_out) {
  float inv_len = inversesqrt(dot(real, real));
  real *= inv_len;
  dual *= inv_len;
  vec3 t = 2.0 * (real.w * dual.xyz - dual.w * real.xyz + cross(real.xyz, dual.xyz));
  p_out = quat_rotate(real, p) + t;
  n_out = quat_rotate(real, n);
}

#endif
