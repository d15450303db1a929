#version 450
// One triangle over the screen at the far plane; the fragment shader paints the sky.
// The view ray is interpolated in homogeneous form (exact under perspective), so the
// fragment shader does no matrix work.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = 0) out vec4 out_far;

void main() {
  vec2 p = vec2((gl_VertexIndex << 1) & 2, gl_VertexIndex & 2);
  vec2 ndc = p * 2.0 - 1.0;
  out_far = scene.inv_view_proj * vec4(ndc, 1.0, 1.0);
  gl_Position = vec4(ndc, 1.0, 1.0);
}
