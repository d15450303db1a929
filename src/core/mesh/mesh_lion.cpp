// The lion-head prop mesh (mesh.h): ellipsoids and cones in the head's frame.
#include "mesh_common.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

namespace meihua {
namespace {

using namespace mesh_detail;

// A closed lathe: poles at local z = -1 and +1 of a unit sphere, `stacks` - 1 rings,
// mapped through an affine `frame` (scale, rotate, translate). Colour from the unit
// sphere direction.
void add_ellipsoid(Mesh& m, const glm::mat4& frame, int stacks, int slices,
                   const std::function<Color(const glm::vec3&)>& color) {
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  auto put = [&](const glm::vec3& d) {
    m.positions.push_back(glm::vec3(frame * glm::vec4(d, 1.0f)));
    m.colors.push_back(color(d));
  };
  put({0, 0, -1});
  for (int k = 1; k < stacks; ++k) {
    const float th = kPi * static_cast<float>(k) / static_cast<float>(stacks);
    for (int j = 0; j < slices; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(slices);
      put({std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), -std::cos(th)});
    }
  }
  put({0, 0, 1});
  const size_t first_index = m.indices.size();
  append_tube_indices(m.indices, base, stacks - 1, slices);
  // A mirroring frame would turn the winding inside out.
  if (glm::determinant(glm::mat3(frame)) < 0.0f) {
    for (size_t t = first_index; t + 2 < m.indices.size(); t += 3) std::swap(m.indices[t + 1], m.indices[t + 2]);
  }
  accumulate_normals(m.positions, m.indices, first_index, m.normals);
}

// A closed cone: base centre, a base ring, a mid ring, apex; `dir` is the axis (its
// length the height).
void add_cone(Mesh& m, const glm::vec3& base_centre, const glm::vec3& dir, float radius, int slices, Color base_color,
              Color tip_color) {
  const float height = glm::length(dir);
  const glm::vec3 a = dir / height;
  const glm::vec3 helper = std::abs(a.y) < 0.9f ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
  const glm::vec3 u = glm::normalize(glm::cross(helper, a));
  const glm::vec3 v = glm::cross(a, u);
  const uint32_t base = static_cast<uint32_t>(m.positions.size());
  m.positions.push_back(base_centre);
  m.colors.push_back(base_color);
  const std::array<std::pair<float, float>, 3> rings{{{0.0f, 1.0f}, {0.45f, 0.6f}, {0.8f, 0.22f}}};
  for (auto [f, r] : rings) {
    for (int j = 0; j < slices; ++j) {
      const float phi = 2.0f * kPi * static_cast<float>(j) / static_cast<float>(slices);
      m.positions.push_back(base_centre + a * (f * height) + radius * r * (std::cos(phi) * u + std::sin(phi) * v));
      m.colors.push_back(f > 0.6f ? tip_color : base_color);
    }
  }
  m.positions.push_back(base_centre + dir);
  m.colors.push_back(tip_color);
  const size_t first_index = m.indices.size();
  append_tube_indices(m.indices, base, static_cast<int>(rings.size()), slices);
  accumulate_normals(m.positions, m.indices, first_index, m.normals);
}

glm::mat4 ellipsoid_frame(const glm::vec3& centre, const glm::vec3& radii, const glm::mat4& rotation = glm::mat4(1.0f)) {
  return glm::translate(glm::mat4(1.0f), centre) * rotation * glm::scale(glm::mat4(1.0f), radii);
}

std::function<Color(const glm::vec3&)> solid(Color c) {
  return [c](const glm::vec3&) { return c; };
}

}  // namespace

Mesh build_lion_head_mesh(const MeshDetail& detail) {
  const int seg = clamp_segments(detail);
  const int big_slices = seg, big_stacks = std::max(4, seg / 2);
  const int small_slices = std::max(6, seg / 2), small_stacks = std::max(4, seg / 4);
  const glm::vec3 kLionOffset{0.0f, 0.0f, -0.06f};
  Mesh m;

  // Head shell: red, a gold band across the forehead, a green crest on top, gold cheeks;
  // the bands fade into each other (smoothstep), so they read cleanly at any detail.
  const glm::vec3 shell_c{0.0f, 0.16f, -0.02f}, shell_r{0.32f, 0.26f, 0.30f};
  add_ellipsoid(m, ellipsoid_frame(shell_c, shell_r), big_stacks, big_slices, [&](const glm::vec3& d) {
    const float band = smoothstep(0.40f, 0.50f, d.y) * (1.0f - smoothstep(0.62f, 0.72f, d.y));
    const float crest = smoothstep(0.74f, 0.84f, d.y);
    const float cheek = smoothstep(0.25f, 0.45f, d.z) * (1.0f - smoothstep(-0.05f, 0.15f, d.y)) * smoothstep(0.35f, 0.55f, std::abs(d.x));
    return mix_color(mix_color(Palette::lion_red, Palette::lion_gold, std::max(band, cheek)), Palette::lion_green, crest);
  });
  // Snout (upper jaw) with a gold ridge, and a gold nose.
  add_ellipsoid(m, ellipsoid_frame({0.0f, 0.04f, 0.22f}, {0.24f, 0.10f, 0.14f}), big_stacks, big_slices,
                [&](const glm::vec3& d) { return mix_color(Palette::lion_red, Palette::lion_gold, smoothstep(0.45f, 0.65f, d.y)); });
  add_ellipsoid(m, ellipsoid_frame({0.0f, 0.10f, 0.35f}, {0.075f, 0.05f, 0.05f}), small_stacks, small_slices,
                solid(Palette::lion_gold));
  // The dark mouth between the jaws.
  add_ellipsoid(m, ellipsoid_frame({0.0f, -0.07f, 0.12f}, {0.20f, 0.09f, 0.13f}), big_stacks, big_slices,
                solid(Palette::mouth));
  // Lower jaw: its own part, hinged open about X at the back of the mouth.
  const glm::vec3 hinge{0.0f, -0.05f, 0.02f};
  const glm::mat4 jaw_open = glm::translate(glm::mat4(1.0f), hinge) *
                             glm::rotate(glm::mat4(1.0f), deg_to_rad(30.0f), glm::vec3(1, 0, 0)) *
                             glm::translate(glm::mat4(1.0f), -hinge);
  add_ellipsoid(m, jaw_open * ellipsoid_frame({0.0f, -0.09f, 0.20f}, {0.22f, 0.06f, 0.16f}), big_stacks, big_slices,
                [&](const glm::vec3& d) { return mix_color(Palette::lion_red, Palette::lion_green, smoothstep(0.35f, 0.55f, d.y)); });
  // Teeth: white cones down from the snout's front rim and up from the jaw's.
  for (float x : {-0.15f, -0.09f, -0.03f, 0.03f, 0.09f, 0.15f}) {
    const float rim = 0.171f, depth = 0.1f;
    const float z = 0.22f + 0.9f * depth * std::sqrt(std::max(0.0f, 1.0f - (x / rim) * (x / rim)));
    add_cone(m, {x, -0.02f, z}, {0.0f, -0.045f, 0.0f}, 0.013f, small_slices, Palette::white, Palette::white);
    const float jz = 0.20f + 0.85f * 0.16f * std::sqrt(std::max(0.0f, 1.0f - (x / 0.2f) * (x / 0.2f)));
    const glm::vec3 jaw_base = glm::vec3(jaw_open * glm::vec4(x, -0.06f, jz, 1.0f));
    const glm::vec3 jaw_up = glm::vec3(jaw_open * glm::vec4(0.0f, 0.04f, 0.0f, 0.0f));
    add_cone(m, jaw_base, jaw_up, 0.012f, small_slices, Palette::white, Palette::white);
  }
  // Big eyes: white balls with black pupils, under angry green brows.
  for (float sx : {1.0f, -1.0f}) {
    const glm::vec3 eye{sx * 0.135f, 0.22f, 0.22f};
    add_ellipsoid(m, ellipsoid_frame(eye, glm::vec3(0.075f)), small_stacks * 2, small_slices * 2,
                  solid(Palette::white));
    const glm::vec3 look = glm::normalize(glm::vec3(sx * 0.2f, 0.0f, 1.0f));
    add_ellipsoid(m, ellipsoid_frame(eye + look * 0.06f, glm::vec3(0.032f)), small_stacks, small_slices,
                  solid(Palette::black));
    const glm::mat4 tilt = glm::rotate(glm::mat4(1.0f), sx * deg_to_rad(-15.0f), glm::vec3(0, 0, 1));
    add_ellipsoid(m, ellipsoid_frame({sx * 0.14f, 0.305f, 0.22f}, {0.10f, 0.032f, 0.06f}, tilt), small_stacks,
                  small_slices, solid(Palette::lion_green));
    const glm::mat4 ear_tilt = glm::rotate(glm::mat4(1.0f), sx * deg_to_rad(-25.0f), glm::vec3(0, 0, 1));
    add_ellipsoid(m, ellipsoid_frame({sx * 0.26f, 0.34f, -0.04f}, {0.05f, 0.10f, 0.03f}, ear_tilt), small_stacks,
                  small_slices, [&](const glm::vec3& d) { return mix_color(Palette::lion_green, Palette::lion_gold, smoothstep(0.4f, 0.7f, d.y)); });
  }
  // Silver mirror on the forehead and the single gold horn above it.
  {
    const glm::vec3 facing = glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f));
    const glm::mat4 face = glm::mat4(glm::mat3(glm::vec3(1, 0, 0), glm::cross(facing, glm::vec3(1, 0, 0)), facing));
    add_ellipsoid(m, ellipsoid_frame({0.0f, 0.275f, 0.255f}, {0.05f, 0.05f, 0.01f}, face), small_stacks, small_slices,
                  solid(Palette::mirror));
    add_cone(m, {0.0f, 0.36f, 0.14f}, glm::normalize(glm::vec3(0.0f, 0.85f, 0.5f)) * 0.15f, 0.035f, small_slices,
             Palette::lion_gold, Palette::lion_red);
  }
  // White fur trim around the face, on the shell's surface.
  const int tufts = 22;
  for (int i = 0; i < tufts; ++i) {
    const float t = deg_to_rad(-40.0f + 260.0f * static_cast<float>(i) / static_cast<float>(tufts - 1));
    const float alpha = deg_to_rad(58.0f);
    const glm::vec3 d{std::cos(t) * std::sin(alpha), std::sin(t) * std::sin(alpha), std::cos(alpha)};
    add_ellipsoid(m, ellipsoid_frame(shell_c + shell_r * d, glm::vec3(0.042f)), small_stacks, small_slices,
                  solid(Palette::white));
  }
  // White beard hanging under the lower jaw.
  for (float x : {-0.12f, -0.06f, 0.0f, 0.06f, 0.12f}) {
    const float z = 0.16f + 0.06f * std::sqrt(std::max(0.0f, 1.0f - (x / 0.15f) * (x / 0.15f)));
    add_ellipsoid(m, jaw_open * ellipsoid_frame({x, -0.17f, z}, {0.035f, 0.075f, 0.035f}), small_stacks,
                  small_slices, solid(Palette::white));
  }
  // Built around the jaw hinge; the palms hold it a little in front of the hinge, so the
  // head reaches back over the dancer's own head.
  for (glm::vec3& p : m.positions) p += kLionOffset;
  normalize_all(m.normals);
  return m;
}

}  // namespace meihua
