// meihua: the CPU skinning benchmarks' input, shared by `meihua bench` (section skin_cpu,
// src/app/bench_skinning.cpp) and the Google Benchmark binary (bench/bench_core_skinning.cc)
// so both time the same data. Header-only, core types only.
#pragma once

#include "core/rig.h"
#include "core/skinning.h"

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <random>
#include <vector>

namespace meihua::app {

struct SkinBenchData {
  std::vector<glm::mat4> palette;  // the skeleton in a fixed bent pose
  std::vector<glm::vec3> positions, normals, out_positions, out_normals;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
};

// `vertices` random vertices (seed 7), 4 random influences each over the 21-joint palette
// of a posed skeleton, weights summing to 1; outputs sized to match.
inline SkinBenchData make_skin_bench_data(size_t vertices) {
  SkinBenchData d;
  const Skeleton sk;
  std::vector<Transform> pose = bind_pose(sk);
  for (size_t j = 1; j < pose.size(); ++j) {
    pose[j].rotation = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1.0f, 0.5f * static_cast<float>(j), 0.2f)));
  }
  std::vector<glm::mat4> model(kJointCount);
  LocalToModelJob{sk.parents(), pose, glm::mat4(1.0f), model}.run();
  d.palette.resize(kJointCount);
  SkinningPaletteJob{model, sk.inverse_bind_model(), d.palette}.run();
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::uniform_int_distribution<int> pick(0, kJointCount - 1);
  d.positions.reserve(vertices);
  d.normals.reserve(vertices);
  d.joints.reserve(vertices);
  d.weights.reserve(vertices);
  for (size_t i = 0; i < vertices; ++i) {
    d.positions.push_back(glm::vec3(u(rng), u(rng) + 1.0f, u(rng)));
    d.normals.push_back(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + glm::vec3(1e-3f)));
    glm::vec4 w(0.1f + std::abs(u(rng)), 0.1f + std::abs(u(rng)), 0.1f + std::abs(u(rng)), 0.1f + std::abs(u(rng)));
    w /= w.x + w.y + w.z + w.w;
    d.weights.push_back(w);
    d.joints.push_back(glm::u8vec4(pick(rng), pick(rng), pick(rng), pick(rng)));
  }
  d.out_positions.resize(vertices);
  d.out_normals.resize(vertices);
  return d;
}

// A skinning job over `d`: its palette and inputs, writing its outputs (method and path
// left at their defaults for the caller to set).
inline SkinningJob skinning_job(SkinBenchData& d) {
  SkinningJob job;
  job.palette = d.palette;
  job.positions = d.positions;
  job.normals = d.normals;
  job.joints = d.joints;
  job.weights = d.weights;
  job.out_positions = d.out_positions;
  job.out_normals = d.out_normals;
  return job;
}

}  // namespace meihua::app
