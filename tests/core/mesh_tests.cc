#include "core/mesh/mesh.h"

#include "core/anim/rig.h"
#include "core/anim/skinning.h"

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <map>
#include <set>
#include <utility>
#include <vector>

namespace meihua {
namespace {

// Each directed edge exactly once and its reverse present: a closed, consistently
// oriented surface (every edge shared by exactly two triangles).
::testing::AssertionResult closed_and_oriented(const std::vector<uint32_t>& indices) {
  std::map<std::pair<uint32_t, uint32_t>, int> directed;
  for (size_t t = 0; t + 2 < indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = indices[t + static_cast<size_t>(e)], b = indices[t + static_cast<size_t>((e + 1) % 3)];
      if (++directed[{a, b}] > 1) return ::testing::AssertionFailure() << "edge " << a << "-" << b << " used twice the same way";
    }
  }
  for (const auto& [edge, n] : directed) {
    if (!directed.count({edge.second, edge.first})) {
      return ::testing::AssertionFailure() << "edge " << edge.first << "-" << edge.second << " has one triangle";
    }
  }
  return ::testing::AssertionSuccess();
}

double signed_volume(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
  double v = 0.0;
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    v += glm::dot(glm::dvec3(p[idx[t]]), glm::cross(glm::dvec3(p[idx[t + 1]]), glm::dvec3(p[idx[t + 2]]))) / 6.0;
  }
  return v;
}

double min_triangle_area(const std::vector<glm::vec3>& p, const std::vector<uint32_t>& idx) {
  double a = 1e30;
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::dvec3 p0(p[idx[t]]), p1(p[idx[t + 1]]), p2(p[idx[t + 2]]);
    a = std::min(a, 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0)));
  }
  return a;
}

// Fraction of triangles whose face normal agrees with their vertex normals.
double normals_agree_fraction(const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n,
                              const std::vector<uint32_t>& idx) {
  size_t ok = 0;
  for (size_t t = 0; t + 2 < idx.size(); t += 3) {
    const glm::vec3 f = glm::cross(p[idx[t + 1]] - p[idx[t]], p[idx[t + 2]] - p[idx[t]]);
    if (glm::dot(f, n[idx[t]] + n[idx[t + 1]] + n[idx[t + 2]]) > 0.0f) ++ok;
  }
  return static_cast<double>(ok) / static_cast<double>(idx.size() / 3);
}

void expect_sane_geometry(const std::vector<glm::vec3>& p, const std::vector<glm::vec3>& n,
                          const std::vector<uint32_t>& idx, double min_area) {
  ASSERT_EQ(idx.size() % 3, 0u);
  ASSERT_EQ(n.size(), p.size());
  for (uint32_t i : idx) ASSERT_LT(i, p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(is_finite(p[i]));
    ASSERT_NEAR(glm::length(n[i]), 1.0f, 1e-5f) << "vertex " << i;
  }
  EXPECT_GT(min_triangle_area(p, idx), min_area);
  EXPECT_GT(normals_agree_fraction(p, n, idx), 0.995);
}

TEST(PerformerMesh, WeightsAreValidAndSmoothlyBlended) {
  const Skeleton sk;
  const SkinnedMesh m = build_performer_mesh(sk);
  ASSERT_EQ(m.joints.size(), m.vertex_count());
  ASSERT_EQ(m.weights.size(), m.vertex_count());
  ASSERT_EQ(m.colors.size(), m.vertex_count());
  size_t blended = 0, three = 0;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec4 w = m.weights[i];
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(std::isfinite(w[k]));
      ASSERT_GE(w[k], 0.0f);
      ASSERT_LT(m.joints[i][k], kJointCount);
      if (k > 0) {
        ASSERT_LE(w[k], w[k - 1]) << "vertex " << i << " weights not sorted";
      }
      if (w[k] == 0.0f) {
        ASSERT_EQ(m.joints[i][k], 0) << "unused slot with a joint";
      }
    }
    ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-6f);
    if (w.y > 0.0f) ++blended;
    if (w.z > 0.0f) ++three;
  }
  // Joints blend over regions, not hard seams; some vertices take three bones.
  EXPECT_GT(blended, m.vertex_count() / 10);
  EXPECT_GT(three, 0u);

  // Along the left upper arm -> forearm the elbow weight rises monotonically 0 -> 1.
  std::vector<std::pair<float, float>> along;  // (x, elbow weight) of arm vertices on the axis' top line
  const glm::vec3 elbow = sk.bind_position(joint::left_elbow);
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 p = m.positions[i];
    if (p.x < elbow.x - 0.15f || p.x > elbow.x + 0.15f || std::abs(p.z - elbow.z) > 0.004f || p.y < elbow.y) continue;
    float we = 0.0f;
    for (int k = 0; k < 4; ++k) {
      if (m.joints[i][k] == joint::left_elbow) we += m.weights[i][k];
    }
    along.push_back({p.x, we});
  }
  ASSERT_GT(along.size(), 10u);
  std::sort(along.begin(), along.end());
  EXPECT_NEAR(along.front().second, 0.0f, 1e-6f);
  EXPECT_NEAR(along.back().second, 1.0f, 1e-6f);
  float max_step = 0.0f;
  for (size_t i = 1; i < along.size(); ++i) {
    EXPECT_GE(along[i].second, along[i - 1].second - 1e-6f);
    max_step = std::max(max_step, along[i].second - along[i - 1].second);
  }
  EXPECT_LT(max_step, 0.5f) << "the elbow blend is a hard seam";
}

TEST(PerformerMesh, GeometryIsClosedOutwardAndNonDegenerate) {
  const Skeleton sk;
  for (int segments : {6, 18, 32}) {
    MeshDetail d;
    d.segments = segments;
    const SkinnedMesh m = build_performer_mesh(sk, d);
    SCOPED_TRACE(segments);
    expect_sane_geometry(m.positions, m.normals, m.indices, 1e-9);
    EXPECT_TRUE(closed_and_oriented(m.indices));
    // Outward faces give a positive volume; a 1.70 m body is some 0.05-0.10 m^3.
    const double vol = signed_volume(m.positions, m.indices);
    EXPECT_GT(vol, 0.04);
    EXPECT_LT(vol, 0.12);
  }
}

TEST(PerformerMesh, VertexCountFollowsDetailFrom5kTo200k) {
  const Skeleton sk;
  size_t last = 0;
  for (int segments : {6, 12, 18, 24, 32, 48}) {
    MeshDetail d;
    d.segments = segments;
    const SkinnedMesh m = build_performer_mesh(sk, d);
    const MeshSize size = performer_mesh_size(sk, d);
    EXPECT_EQ(size.vertices, m.vertex_count());
    EXPECT_EQ(size.triangles, m.triangle_count());
    EXPECT_GT(m.vertex_count(), last);
    last = m.vertex_count();
  }
  MeshDetail low;
  low.segments = 18;
  EXPECT_GT(performer_mesh_size(sk, low).vertices, 4000u);
  EXPECT_LT(performer_mesh_size(sk, low).vertices, 6500u);
  MeshDetail high;
  high.segments = 104;
  EXPECT_GT(performer_mesh_size(sk, high).vertices, 180000u);
  EXPECT_LT(performer_mesh_size(sk, high).vertices, 240000u);
  // Rings along and segments around both count.
  MeshDetail dense = low;
  dense.rings_per_metre = 200;
  EXPECT_GT(performer_mesh_size(sk, dense).vertices, performer_mesh_size(sk, low).vertices);
  // Asking for a count gives the smallest detail that reaches it.
  for (size_t want : {size_t{5000}, size_t{50000}, size_t{200000}}) {
    const MeshDetail got = performer_detail_for_vertices(sk, want);
    EXPECT_GE(performer_mesh_size(sk, got).vertices, want);
    MeshDetail smaller = got;
    smaller.segments -= 1;
    EXPECT_LT(performer_mesh_size(sk, smaller).vertices, want);
  }
}

TEST(PerformerMesh, ScalesWithTheSkeletonAndRefusesABadHeight) {
  const Skeleton tall(Proportions{2.0f});
  const SkinnedMesh m = build_performer_mesh(tall);
  float top = 0.0f;
  for (const glm::vec3& p : m.positions) top = std::max(top, p.y);
  EXPECT_NEAR(top, 2.0f, 0.02f);
  // Rings are spaced per metre, so the taller body has more of them.
  EXPECT_GT(m.vertex_count(), build_performer_mesh(Skeleton{}).vertex_count());
  EXPECT_EQ(m.vertex_count(), performer_mesh_size(tall).vertices);
  expect_sane_geometry(m.positions, m.normals, m.indices, 1e-9);
  for (float bad : {0.0f, -1.0f, NAN}) {
    const Skeleton broken(Proportions{bad});
    EXPECT_EQ(build_performer_mesh(broken).vertex_count(), 0u);
    EXPECT_EQ(performer_mesh_size(broken).vertices, 0u);
  }
}

TEST(PerformerMesh, TheLargestDetailBuildsAndStaysValid) {
  const Skeleton sk;
  MeshDetail d;
  d.segments = 104;
  const SkinnedMesh m = build_performer_mesh(sk, d);
  EXPECT_GT(m.vertex_count(), 180000u);
  expect_sane_geometry(m.positions, m.normals, m.indices, 1e-12);
  for (const glm::vec4& w : m.weights) ASSERT_NEAR(w.x + w.y + w.z + w.w, 1.0f, 1e-6f);
}

int dominant(const SkinnedMesh& m, size_t i) { return m.joints[i][0]; }

TEST(PerformerMesh, LooksLikeABodyInCostume) {
  const Skeleton sk;
  const SkinnedMesh m = build_performer_mesh(sk);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_NEAR(hi.y, sk.proportions().height, 0.02f);  // crown at the height
  EXPECT_NEAR(lo.y, 0.0f, 0.01f);                     // soles on the floor
  EXPECT_NEAR(hi.x, -lo.x, 1e-4f);                    // symmetric
  EXPECT_GT(hi.x, 0.85f);                             // T-pose arm span ~1.85 m
  EXPECT_LT(hi.x, 1.0f);
  EXPECT_GT(hi.z, sk.bind_position(joint::left_toe).z);  // toes reach forward

  // Chest wider than waist: torso half-width at the chest joint vs the spine joint.
  auto torso_half_width = [&](int j) {
    const float y = sk.bind_position(j).y;
    float w = 0.0f;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      const int d = dominant(m, i);
      if ((d == joint::chest || d == joint::spine || d == joint::pelvis) && std::abs(m.positions[i].y - y) < 0.01f) {
        w = std::max(w, std::abs(m.positions[i].x));
      }
    }
    return w;
  };
  EXPECT_GT(torso_half_width(joint::chest), 1.15f * torso_half_width(joint::spine));

  // Feet point forward along the toe; the foot is longer than wide.
  float toe_z = -1e9f, heel_z = 1e9f, foot_x = 0.0f;
  const glm::vec3 ankle = sk.bind_position(joint::left_ankle);
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 p = m.positions[i];
    if (p.y < 0.03f && p.x > 0.0f) {
      toe_z = std::max(toe_z, p.z);
      heel_z = std::min(heel_z, p.z);
      foot_x = std::max(foot_x, std::abs(p.x - ankle.x));
    }
  }
  EXPECT_GT(toe_z - ankle.z, 0.15f);
  EXPECT_LT(heel_z - ankle.z, -0.05f);
  EXPECT_GT(toe_z - heel_z, 3.0f * foot_x);

  // Costume colours by region: gold trousers on the thighs, red sash, black top on the
  // chest, skin-toned hands and face, black shoes.
  auto color_near = [&](const glm::vec3& at, float radius) {
    std::map<std::tuple<int, int, int>, int> counts;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      if (glm::length(m.positions[i] - at) < radius) ++counts[{m.colors[i].x, m.colors[i].y, m.colors[i].z}];
    }
    std::tuple<int, int, int> best{-1, -1, -1};
    int n = 0;
    for (auto& [c, k] : counts) {
      if (k > n) {
        n = k;
        best = c;
      }
    }
    return glm::ivec3(std::get<0>(best), std::get<1>(best), std::get<2>(best));
  };
  const float h = sk.proportions().height;
  const glm::ivec3 thigh = color_near(glm::mix(sk.bind_position(joint::left_hip), sk.bind_position(joint::left_knee), 0.5f), 0.12f);
  EXPECT_GT(thigh.x, 200);
  EXPECT_GT(thigh.y, 140);
  EXPECT_LT(thigh.z, 80);  // gold
  const float pelvis_y = sk.bind_position(joint::pelvis).y, spine_y = sk.bind_position(joint::spine).y;
  const glm::ivec3 sash = color_near({0.0f, 0.5f * (pelvis_y + spine_y) + 0.01f * h, 0.12f}, 0.03f);
  EXPECT_GT(sash.x, 150);
  EXPECT_LT(sash.y, 60);  // red
  const glm::ivec3 chest = color_near(sk.bind_position(joint::chest) + glm::vec3(0, 0, 0.13f), 0.05f);
  EXPECT_LT(chest.x + chest.y + chest.z, 120);  // black top
  const glm::vec3 hand = sk.bind_position(joint::left_wrist) + glm::vec3(0.08f, 0, 0);
  const glm::ivec3 skin = color_near(hand, 0.05f);
  EXPECT_GT(skin.x, 180);
  EXPECT_GT(skin.x, skin.z + 50);
  const glm::ivec3 face = color_near(sk.bind_position(joint::head) + glm::vec3(0, 0.06f, 0.12f), 0.04f);
  EXPECT_EQ(face, skin);
  const glm::ivec3 shoe = color_near(sk.bind_position(joint::left_toe) + glm::vec3(0, 0.02f, 0), 0.03f);
  EXPECT_LT(shoe.x + shoe.y + shoe.z, 80);
}

// Skins the mesh with a pose and returns the deformed positions.
std::vector<glm::vec3> skin(const Skeleton& sk, const SkinnedMesh& m, const std::vector<Transform>& pose,
                            SkinningMethod method) {
  std::vector<glm::mat4> model(kJointCount), palette(kJointCount);
  EXPECT_TRUE((LocalToModelJob{sk.parents(), pose, glm::mat4(1.0f), model}.run()));
  EXPECT_TRUE((SkinningPaletteJob{model, sk.inverse_bind_model(), palette}.run()));
  std::vector<glm::vec3> out(m.vertex_count()), out_n(m.vertex_count());
  SkinningJob job;
  job.method = method;
  job.palette = palette;
  job.positions = m.positions;
  job.normals = m.normals;
  job.joints = m.joints;
  job.weights = m.weights;
  job.out_positions = out;
  job.out_normals = out_n;
  EXPECT_TRUE(job.run());
  for (const glm::vec3& n : out_n) EXPECT_NEAR(glm::length(n), 1.0f, 1e-4f);
  return out;
}

TEST(PerformerMesh, DeformsWithoutCracksAtBentJoints) {
  const Skeleton sk;
  const SkinnedMesh m = build_performer_mesh(sk);
  std::vector<Transform> pose = bind_pose(sk);
  auto rot = [](float deg, glm::vec3 axis) { return glm::angleAxis(deg_to_rad(deg), glm::normalize(axis)); };
  pose[joint::left_elbow].rotation = rot(-90.0f, {0, 1, 0});    // forearm forward
  pose[joint::right_elbow].rotation = rot(90.0f, {0, 1, 0});
  pose[joint::left_knee].rotation = rot(90.0f, {1, 0, 0});      // shin backward
  pose[joint::right_hip].rotation = rot(-90.0f, {1, 0, 0});     // thigh forward
  pose[joint::left_shoulder].rotation = rot(80.0f, {0, 0, 1});  // arm up
  pose[joint::neck].rotation = rot(40.0f, {0, 1, 0});
  pose[joint::left_ankle].rotation = rot(30.0f, {1, 0, 0});
  pose[joint::spine].rotation = rot(25.0f, {1, 0, 0});

  std::set<std::pair<uint32_t, uint32_t>> edges;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    for (int e = 0; e < 3; ++e) {
      const uint32_t a = m.indices[t + static_cast<size_t>(e)], b = m.indices[t + static_cast<size_t>((e + 1) % 3)];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
  }
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    const std::vector<glm::vec3> d = skin(sk, m, pose, method);
    float worst = 0.0f;
    for (auto [a, b] : edges) {
      const float rest = glm::length(m.positions[a] - m.positions[b]);
      const float now = glm::length(d[a] - d[b]);
      ASSERT_TRUE(std::isfinite(now));
      worst = std::max(worst, now / rest);
    }
    // A hard seam at a 90 degree joint stretches the edges across it by the limb's
    // radius over an edge length (6-14x in this pose); the smooth blends keep it at 1.5-2.5.
    EXPECT_LT(worst, 2.75f) << "method " << static_cast<int>(method);
    // The bent forearm really moved: the left fingertip is now in front of the elbow.
    float max_z = -1e9f;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      if (m.joints[i][0] == joint::left_wrist) max_z = std::max(max_z, d[i].z);
    }
    EXPECT_GT(max_z, 0.3f);
    // Topology is untouched, so the deformed surface is still closed and has volume.
    EXPECT_TRUE(closed_and_oriented(m.indices));
    EXPECT_GT(signed_volume(d, m.indices), 0.8 * signed_volume(m.positions, m.indices));
  }
}

TEST(LionHeadMesh, RecognisableClosedAndColoured) {
  const Mesh m = build_lion_head_mesh();
  expect_sane_geometry(m.positions, m.normals, m.indices, 1e-10);
  EXPECT_TRUE(closed_and_oriented(m.indices));
  EXPECT_GT(signed_volume(m.positions, m.indices), 0.05);
  ASSERT_EQ(m.colors.size(), m.vertex_count());
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_GT(hi.x - lo.x, 0.6f);  // ~0.6-0.7 m wide
  EXPECT_LT(hi.x - lo.x, 0.72f);
  EXPECT_NEAR(hi.x, -lo.x, 1e-4f);  // symmetric about the dancer's midline
  EXPECT_GT(hi.y, 0.4f);            // above the palms...
  EXPECT_GT(hi.z, 0.3f);            // ...and in front
  EXPECT_LT(lo.y, -0.15f);          // the open jaw and beard hang below
  // The highest point is the horn tip (gold/red), on the midline.
  size_t top = 0;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    if (m.positions[i].y > m.positions[top].y) top = i;
  }
  EXPECT_NEAR(m.positions[top].x, 0.0f, 1e-4f);
  // Colours: red, gold, green, white (eyes, fur), black (pupils) all present.
  auto has = [&](auto pred) {
    for (const glm::u8vec4& c : m.colors) {
      if (pred(glm::ivec3(c))) return true;
    }
    return false;
  };
  EXPECT_TRUE(has([](glm::ivec3 c) { return c.x > 180 && c.y < 60 && c.z < 60; }));
  EXPECT_TRUE(has([](glm::ivec3 c) { return c.x > 200 && c.y > 150 && c.z < 80; }));
  EXPECT_TRUE(has([](glm::ivec3 c) { return c.y > 120 && c.x < 80 && c.z < 120; }));
  EXPECT_TRUE(has([](glm::ivec3 c) { return c.x > 230 && c.y > 230 && c.z > 230; }));
  EXPECT_TRUE(has([](glm::ivec3 c) { return c.x < 30 && c.y < 30 && c.z < 30; }));
  // White eye with a black pupil in front of it on each side.
  for (float sx : {1.0f, -1.0f}) {
    double white_z = 0.0, black_z = -1e9;
    int whites = 0;
    for (size_t i = 0; i < m.vertex_count(); ++i) {
      const glm::vec3 p = m.positions[i];
      if (p.x * sx < 0.05f || p.y < 0.12f || p.y > 0.32f) continue;
      if (m.colors[i].x < 30) black_z = std::max(black_z, static_cast<double>(p.z));
      if (m.colors[i].x > 235 && m.colors[i].z > 235 && p.z > 0.0f) {
        white_z += p.z;
        ++whites;
      }
    }
    ASSERT_GT(whites, 10) << "no eye white on side " << sx;
    EXPECT_GT(black_z, white_z / whites + 0.03) << "no pupil in front of the eye on side " << sx;
  }
  // Detail scales the tessellation.
  MeshDetail fine;
  fine.segments = 64;
  EXPECT_GT(build_lion_head_mesh(fine).vertex_count(), 2 * m.vertex_count());
}

TEST(PoleMesh, CylinderWithTopDisc) {
  const Mesh m = build_pole_mesh(0.15f, 2.0f, 24);
  expect_sane_geometry(m.positions, m.normals, m.indices, 1e-8);
  size_t top = 0;
  for (size_t i = 0; i < m.vertex_count(); ++i) {
    const glm::vec3 p = m.positions[i];
    EXPECT_GE(p.y, 0.0f);
    EXPECT_LE(p.y, 2.0f);
    EXPECT_LE(glm::length(glm::vec2(p.x, p.z)), 0.15f + 1e-5f);
    if (m.normals[i].y > 0.99f) {
      ++top;
      EXPECT_FLOAT_EQ(p.y, 2.0f);
    }
  }
  EXPECT_EQ(top, 25u);  // disc ring + centre
  // Face normals agree with vertex normals everywhere (outward side, upward top).
  EXPECT_EQ(normals_agree_fraction(m.positions, m.normals, m.indices), 1.0);
  EXPECT_EQ(m.triangle_count(), 3u * 24u);
  EXPECT_EQ(build_pole_mesh(0.0f, 2.0f).vertex_count(), 0u);
  EXPECT_EQ(build_pole_mesh(0.1f, -1.0f).vertex_count(), 0u);
  EXPECT_EQ(build_pole_mesh(0.1f, NAN).vertex_count(), 0u);
}

TEST(FloorGrid, CheckerPlaneFacingUp) {
  const Mesh m = build_floor_grid(5.0f, 10);
  expect_sane_geometry(m.positions, m.normals, m.indices, 1e-6);
  EXPECT_EQ(m.vertex_count(), 4u * 100u);
  EXPECT_EQ(m.triangle_count(), 2u * 100u);
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    const glm::vec3 f = glm::cross(m.positions[m.indices[t + 1]] - m.positions[m.indices[t]],
                                   m.positions[m.indices[t + 2]] - m.positions[m.indices[t]]);
    ASSERT_GT(f.y, 0.0f);
  }
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const glm::vec3& p : m.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  EXPECT_FLOAT_EQ(lo.x, -5.0f);
  EXPECT_FLOAT_EQ(hi.z, 5.0f);
  EXPECT_EQ(lo.y, 0.0f);
  EXPECT_EQ(hi.y, 0.0f);
  EXPECT_NE(m.colors.front(), m.colors[4]);  // neighbouring cells differ
  EXPECT_EQ(build_floor_grid(-1.0f).vertex_count(), 0u);
}

}  // namespace
}  // namespace meihua
