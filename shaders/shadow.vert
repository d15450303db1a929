#version 450
// Depth-only pass from the sun: the same vertex buffers as mesh.vert, position only.
#extension GL_GOOGLE_include_directive : require
#include "scene.glsl"

layout(location = kPositionLocation) in vec3 in_position;

void main() {
  gl_Position = scene.light_view_proj * (draw.model * vec4(in_position, 1.0));
}
