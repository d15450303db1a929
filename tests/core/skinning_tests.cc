#include "core/anim/skinning.h"

#include "core/mesh/mesh.h"
#include "core/anim/rig.h"

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace meihua {
namespace {

// Random skinning input: rigid palette, unit normals, 1-4 influences sorted descending.
struct RandomSkin {
  std::vector<glm::mat4> palette;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
};

RandomSkin random_skin(size_t vertices, int joint_count, uint32_t seed, int max_influences = 4) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> pick(0, joint_count - 1);
  std::uniform_int_distribution<int> count(1, max_influences);
  RandomSkin s;
  for (int j = 0; j < joint_count; ++j) {
    const glm::vec3 axis = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(0.0f, 0.0f, 1e-3f));
    s.palette.push_back(glm::translate(glm::mat4(1.0f), glm::vec3(u(rng), u(rng), u(rng))) *
                        glm::mat4_cast(glm::angleAxis(3.0f * u(rng), axis)));
  }
  for (size_t i = 0; i < vertices; ++i) {
    s.positions.push_back(glm::vec3(u(rng), u(rng), u(rng)) * 2.0f);
    s.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(1e-3f)));
    const int n = count(rng);
    glm::vec4 w(0.0f);
    glm::u8vec4 j(0);
    float sum = 0.0f;
    for (int k = 0; k < n; ++k) {
      w[k] = 0.05f + std::abs(u(rng));
      j[k] = static_cast<uint8_t>(pick(rng));
      sum += w[k];
    }
    w /= sum;
    // Sort descending (the mesh's contract; the skinning does not rely on it).
    for (int a = 0; a < 4; ++a) {
      for (int b = a + 1; b < 4; ++b) {
        if (w[b] > w[a]) {
          std::swap(w[a], w[b]);
          std::swap(j[a], j[b]);
        }
      }
    }
    s.joints.push_back(j);
    s.weights.push_back(w);
  }
  return s;
}

SkinningJob make_job(const RandomSkin& s, std::vector<glm::vec3>& out_p, std::vector<glm::vec3>& out_n,
                     SkinningMethod method = SkinningMethod::lbs, SkinningPath path = SkinningPath::fastest) {
  out_p.assign(s.positions.size(), glm::vec3(0.0f));
  out_n.assign(s.normals.size(), glm::vec3(0.0f));
  SkinningJob job;
  job.method = method;
  job.path = path;
  job.palette = s.palette;
  job.positions = s.positions;
  job.normals = s.normals;
  job.joints = s.joints;
  job.weights = s.weights;
  job.out_positions = out_p;
  job.out_normals = out_n;
  return job;
}

TEST(SkinningPaletteJob, ValidatesAndMultiplies) {
  const Skeleton sk;
  std::vector<glm::mat4> model(sk.bind_model().begin(), sk.bind_model().end());
  model[joint::left_elbow] = model[joint::left_elbow] * glm::rotate(glm::mat4(1.0f), 1.0f, glm::vec3(0, 1, 0));
  std::vector<glm::mat4> palette(kJointCount);
  SkinningPaletteJob job{model, sk.inverse_bind_model(), palette};
  ASSERT_TRUE(job.validate());
  ASSERT_TRUE(job.run());
  for (int j = 0; j < kJointCount; ++j) {
    const glm::mat4 expect = model[static_cast<size_t>(j)] * sk.inverse_bind_model()[static_cast<size_t>(j)];
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) EXPECT_FLOAT_EQ(palette[static_cast<size_t>(j)][c][r], expect[c][r]);
    }
  }
  std::vector<glm::mat4> small(3);
  EXPECT_FALSE((SkinningPaletteJob{model, sk.inverse_bind_model(), small}.run()));
  EXPECT_FALSE((SkinningPaletteJob{{}, {}, palette}.validate()));
  EXPECT_FALSE((SkinningPaletteJob{model, std::span<const glm::mat4>(sk.inverse_bind_model()).first(5), palette}.validate()));
}

TEST(SkinningJob, ValidityDropEachRequiredInput) {
  const RandomSkin s = random_skin(10, 5, 1);
  std::vector<glm::vec3> op, on;
  const SkinningJob good = make_job(s, op, on);
  ASSERT_TRUE(good.validate());
  ASSERT_TRUE(good.run());

  SkinningJob j = good;
  j.palette = {};
  EXPECT_FALSE(j.validate());
  EXPECT_FALSE(j.run());
  j = good;
  j.joints = {};
  EXPECT_FALSE(j.validate());
  j = good;
  j.weights = {};
  EXPECT_FALSE(j.validate());
  j = good;
  j.out_positions = {};
  EXPECT_FALSE(j.validate());
  j = good;
  j.out_positions = std::span<glm::vec3>(op).first(9);
  EXPECT_FALSE(j.validate());
  j = good;
  j.out_normals = {};  // normals given, nowhere to write them
  EXPECT_FALSE(j.validate());
  j = good;
  j.normals = std::span<const glm::vec3>(s.normals).first(9);
  EXPECT_FALSE(j.validate());
  j = good;
  j.positions = std::span<const glm::vec3>(s.positions).first(9);
  EXPECT_FALSE(j.validate());  // joints and weights no longer match

  // Positions only is fine.
  j = good;
  j.normals = {};
  j.out_normals = {};
  EXPECT_TRUE(j.run());
  // An empty mesh is valid and does nothing.
  j = good;
  j.positions = {};
  j.normals = {};
  j.joints = {};
  j.weights = {};
  EXPECT_TRUE(j.run());
}

TEST(SkinningJob, RejectsOutOfRangeJointsAndAliasing) {
  RandomSkin s = random_skin(10, 5, 2);
  std::vector<glm::vec3> op, on;
  // Index 5 with a 5-joint palette, under a zero weight: still refused.
  s.joints[7][3] = 5;
  s.weights[7][3] = 0.0f;
  SkinningJob job = make_job(s, op, on);
  op.assign(10, glm::vec3(7.0f));
  EXPECT_FALSE(job.validate());
  EXPECT_FALSE(job.run());
  EXPECT_EQ(op[0], glm::vec3(7.0f));  // nothing written
  s.joints[7][3] = 4;
  EXPECT_TRUE(make_job(s, op, on).run());

  // More than 256 joints cannot be addressed by 8-bit indices.
  RandomSkin big = random_skin(4, 257, 3);
  for (auto& jv : big.joints) jv = glm::u8vec4(0);
  EXPECT_FALSE(make_job(big, op, on).validate());

  // Skinning in place is refused (the output would overwrite input still to be read).
  std::vector<glm::vec3> inplace = s.positions;
  job = make_job(s, op, on);
  job.positions = inplace;
  job.out_positions = inplace;
  EXPECT_FALSE(job.validate());
  job = make_job(s, op, on);
  job.out_normals = op;  // both outputs in one buffer
  EXPECT_FALSE(job.validate());
}

// Independent reference: double precision, matrices summed entry by entry.
void naive_lbs(const RandomSkin& s, std::vector<glm::dvec3>& p, std::vector<glm::dvec3>& n) {
  p = std::vector<glm::dvec3>(s.positions.size(), glm::dvec3(0.0));
  n = p;
  for (size_t i = 0; i < s.positions.size(); ++i) {
    glm::dmat4 m(0.0);
    for (int k = 0; k < 4; ++k) m += glm::dmat4(s.palette[s.joints[i][k]]) * static_cast<double>(s.weights[i][k]);
    p[i] = glm::dvec3(m * glm::dvec4(glm::dvec3(s.positions[i]), 1.0));
    n[i] = glm::normalize(glm::dmat3(m) * glm::dvec3(s.normals[i]));
  }
}

TEST(SkinningJob, LbsMatchesNaiveReference) {
  const RandomSkin s = random_skin(5003, 21, 4);
  std::vector<glm::dvec3> ref_p, ref_n;
  naive_lbs(s, ref_p, ref_n);
  for (SkinningPath path : {SkinningPath::fastest, SkinningPath::scalar}) {
    std::vector<glm::vec3> op, on;
    ASSERT_TRUE(make_job(s, op, on, SkinningMethod::lbs, path).run());
    double worst_p = 0.0, worst_n = 0.0;
    for (size_t i = 0; i < op.size(); ++i) {
      worst_p = std::max(worst_p, glm::length(glm::dvec3(op[i]) - ref_p[i]));
      worst_n = std::max(worst_n, glm::length(glm::dvec3(on[i]) - ref_n[i]));
    }
    EXPECT_LT(worst_p, 1e-5) << "path " << static_cast<int>(path);
    EXPECT_LT(worst_n, 1e-5) << "path " << static_cast<int>(path);
  }
}

TEST(SkinningJob, FastPathEqualsScalarPath) {
  for (size_t n : {size_t{1}, size_t{2}, size_t{7}, size_t{8}, size_t{1001}}) {
    for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
      const RandomSkin s = random_skin(n, 21, static_cast<uint32_t>(10 + n));
      std::vector<glm::vec3> fp, fn, sp, sn;
      ASSERT_TRUE(make_job(s, fp, fn, method, SkinningPath::fastest).run());
      ASSERT_TRUE(make_job(s, sp, sn, method, SkinningPath::scalar).run());
      for (size_t i = 0; i < n; ++i) {
        EXPECT_LT(glm::length(fp[i] - sp[i]), 2e-6f) << "vertex " << i << " of " << n;
        EXPECT_LT(glm::length(fn[i] - sn[i]), 2e-6f) << "vertex " << i << " of " << n;
        EXPECT_NEAR(glm::length(fn[i]), 1.0f, 1e-5f);
      }
      // Positions only gives the same positions.
      std::vector<glm::vec3> only(n);
      SkinningJob j = make_job(s, sp, sn, method, SkinningPath::fastest);
      j.normals = {};
      j.out_normals = {};
      j.out_positions = only;
      ASSERT_TRUE(j.run());
      for (size_t i = 0; i < n; ++i) EXPECT_EQ(only[i], fp[i]);
    }
  }
  std::printf("SIMD fast path on this machine: %s\n", skinning_has_simd() ? "AVX2+FMA" : "none (scalar)");
}

TEST(SkinningJob, BindPaletteGivesTheRestMesh) {
  const Skeleton sk;
  const SkinnedMesh mesh = build_performer_mesh(sk, {});
  std::vector<glm::mat4> palette(kJointCount);
  ASSERT_TRUE((SkinningPaletteJob{sk.bind_model(), sk.inverse_bind_model(), palette}.run()));
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    for (SkinningPath path : {SkinningPath::fastest, SkinningPath::scalar}) {
      std::vector<glm::vec3> op(mesh.vertex_count()), on(mesh.vertex_count());
      SkinningJob job{method, path, palette, mesh.positions, mesh.normals, mesh.joints, mesh.weights, op, on};
      ASSERT_TRUE(job.run());
      float worst_p = 0.0f, worst_n = 0.0f;
      for (size_t i = 0; i < op.size(); ++i) {
        worst_p = std::max(worst_p, glm::length(op[i] - mesh.positions[i]));
        worst_n = std::max(worst_n, glm::length(on[i] - mesh.normals[i]));
      }
      EXPECT_LT(worst_p, 1e-5f);
      EXPECT_LT(worst_n, 1e-5f);
    }
  }
}

TEST(SkinningJob, DqsEqualsLbsForRigidSingleInfluence) {
  RandomSkin s = random_skin(2000, 21, 5, 1);
  for (const glm::vec4& w : s.weights) ASSERT_EQ(w, glm::vec4(1, 0, 0, 0));
  std::vector<glm::vec3> lp, ln, dp, dn;
  ASSERT_TRUE(make_job(s, lp, ln, SkinningMethod::lbs).run());
  ASSERT_TRUE(make_job(s, dp, dn, SkinningMethod::dqs).run());
  for (size_t i = 0; i < lp.size(); ++i) {
    EXPECT_LT(glm::length(lp[i] - dp[i]), 1e-5f);
    EXPECT_LT(glm::length(ln[i] - dn[i]), 1e-5f);
  }
}

TEST(SkinningJob, DqsHandlesAntipodalQuaternions) {
  // +170 and -170 degrees about Y: their quaternions lie in opposite hemispheres, so
  // an unflipped blend would give the identity. Half and half is the 180 degree turn.
  RandomSkin s;
  s.palette = {glm::rotate(glm::mat4(1.0f), deg_to_rad(170.0f), glm::vec3(0, 1, 0)),
               glm::rotate(glm::mat4(1.0f), deg_to_rad(-170.0f), glm::vec3(0, 1, 0))};
  // 17 copies: two 8-vertex SIMD blocks and a scalar tail.
  s.positions.assign(17, {1, 0, 0});
  s.normals.assign(17, {0, 0, 1});
  s.joints.assign(17, {0, 1, 0, 0});
  s.weights.assign(17, {0.5f, 0.5f, 0, 0});
  for (SkinningPath path : {SkinningPath::fastest, SkinningPath::scalar}) {
    std::vector<glm::vec3> op, on;
    ASSERT_TRUE(make_job(s, op, on, SkinningMethod::dqs, path).run());
    for (size_t i = 0; i < op.size(); ++i) {
      EXPECT_NEAR(op[i].x, -1.0f, 1e-5f);
      EXPECT_NEAR(op[i].z, 0.0f, 1e-5f);
      EXPECT_NEAR(on[i].z, -1.0f, 1e-5f);
    }
  }
}

TEST(SkinningJob, DqsKeepsVolumeUnderTwistLbsCollapses) {
  // A tube along X, radius 0.1, with joint 1 twisted 90 degrees about X; the weights
  // blend linearly over x in [-0.5, 0.5] (candy-wrapper setup).
  const float radius = 0.1f;
  RandomSkin s;
  s.palette = {glm::mat4(1.0f), glm::rotate(glm::mat4(1.0f), deg_to_rad(90.0f), glm::vec3(1, 0, 0))};
  for (int i = 0; i <= 20; ++i) {
    const float x = -1.0f + 0.1f * static_cast<float>(i);
    const float t = std::clamp(x + 0.5f, 0.0f, 1.0f);
    for (int k = 0; k < 16; ++k) {
      const float phi = 2.0f * kPi * static_cast<float>(k) / 16.0f;
      const glm::vec3 radial(0.0f, std::cos(phi), std::sin(phi));
      s.positions.push_back(glm::vec3(x, 0, 0) + radius * radial);
      s.normals.push_back(radial);
      if (t >= 0.5f) {
        s.joints.push_back({1, 0, 0, 0});
        s.weights.push_back({t, 1.0f - t, 0, 0});
      } else {
        s.joints.push_back({0, 1, 0, 0});
        s.weights.push_back({1.0f - t, t, 0, 0});
      }
    }
  }
  auto min_radius_at_middle = [&](const std::vector<glm::vec3>& p) {
    float r = 1e9f;
    for (size_t i = 0; i < p.size(); ++i) {
      if (std::abs(s.positions[i].x) < 1e-4f) r = std::min(r, glm::length(glm::vec2(p[i].y, p[i].z)));
    }
    return r;
  };
  std::vector<glm::vec3> lp, ln, dp, dn;
  ASSERT_TRUE(make_job(s, lp, ln, SkinningMethod::lbs).run());
  ASSERT_TRUE(make_job(s, dp, dn, SkinningMethod::dqs).run());
  const float lbs_r = min_radius_at_middle(lp), dqs_r = min_radius_at_middle(dp);
  EXPECT_NEAR(lbs_r, radius * std::cos(deg_to_rad(45.0f)), 1e-5f);  // LBS shrinks to cos(45)
  EXPECT_NEAR(dqs_r, radius, 1e-5f);                                 // DQS keeps the radius
  EXPECT_GT(dqs_r - lbs_r, 0.25f * radius);
}

TEST(SkinningJob, ZeroNormalStaysZeroAndFinite) {
  RandomSkin s = random_skin(5, 3, 6);
  s.normals[2] = glm::vec3(0.0f);
  for (SkinningMethod method : {SkinningMethod::lbs, SkinningMethod::dqs}) {
    for (SkinningPath path : {SkinningPath::fastest, SkinningPath::scalar}) {
      std::vector<glm::vec3> op, on;
      ASSERT_TRUE(make_job(s, op, on, method, path).run());
      EXPECT_EQ(on[2], glm::vec3(0.0f));
      for (const glm::vec3& n : on) EXPECT_TRUE(is_finite(n));
    }
  }
}

}  // namespace
}  // namespace meihua
