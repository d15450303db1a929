#include "perf/fixtures.h"

#include "core/choreography/demo_performance.h"
#include "core/anim/sampler.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <random>

namespace meihua::bench {

std::vector<float> ease_fractions(size_t count, uint32_t seed) {
  std::vector<float> us(count);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (float& x : us) x = unit(rng);
  return us;
}

std::vector<Ease> typical_eases() {
  return {Ease::ease_in_out(), Ease::ease_in(), Ease::handles(0.2f, 0.7f), Ease::ease_out()};
}

IkGoals natural_ik_goals(const Skeleton& skeleton, Limb limb, int count, bool wild) {
  IkGoals goals;
  goals.limb = limb;
  const LimbJoints lj = limb_joints(limb);
  goals.parent = skeleton.bind_model()[static_cast<size_t>(lj.parent)];
  const glm::vec3 root = skeleton.bind_position(lj.root);
  const float reach = skeleton.bone_length(lj.mid) + skeleton.bone_length(lj.end);
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<Transform> pose = bind_pose(skeleton);
  std::vector<glm::mat4> model(kJointCount);
  const glm::quat turn = glm::angleAxis(2.5f, glm::vec3(0.0f, 0.0f, 1.0f));
  for (int i = 0; i < count; ++i) {
    const glm::vec3 rest = is_leg(limb) ? glm::vec3(0, -1, 0.2f)
                                        : glm::vec3(limb_side(limb) == Side::left ? 0.3f : -0.3f, -0.2f, 1);
    const glm::vec3 dir = glm::normalize(rest + 0.4f * glm::vec3(u(rng), u(rng), u(rng)));
    const glm::vec3 goal = root + dir * reach * (0.65f + 0.3f * (0.5f + 0.5f * u(rng)));
    // The end joint continuing the lower bone: solve without limits, read the mid joint.
    LimbIkJob job = ik_job(skeleton, goals, pose, false, nullptr);
    job.goal_position = goal;
    job.run();
    LocalToModelJob{skeleton.parents(), pose, glm::mat4(1.0f), model}.run();
    const glm::quat natural = glm::normalize(glm::quat_cast(glm::mat3(model[static_cast<size_t>(lj.mid)])));
    goals.positions.push_back(goal);
    goals.rotations.push_back(wild ? natural * turn : natural);
  }
  return goals;
}

LimbIkJob ik_job(const Skeleton& skeleton, const IkGoals& goals, std::span<Transform> pose, bool limits,
                 IkResult* result) {
  LimbIkJob job;
  job.skeleton = &skeleton;
  job.limb = goals.limb;
  job.parent_model = goals.parent;
  job.apply_limits = limits;
  job.pose = pose;
  job.result = result;
  return job;
}

std::vector<Transform> bent_pose(const Skeleton& skeleton, uint32_t seed) {
  std::vector<Transform> pose = bind_pose(skeleton);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (Transform& t : pose) t.rotation = glm::normalize(glm::quat(1.0f, 0.3f * u(rng), 0.3f * u(rng), 0.3f * u(rng)));
  return pose;
}

std::vector<double> random_times(double duration, size_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, duration);
  std::vector<double> t(count);
  for (double& x : t) x = u(rng);
  return t;
}

std::vector<double> frame_times(const Performance& performance) {
  std::vector<double> frames;
  const int n = frame_count(performance.timeline.duration(), performance.fps);
  frames.reserve(static_cast<size_t>(n));
  for (int f = 0; f < n; ++f) frames.push_back(f / performance.fps);
  return frames;
}

namespace {

std::vector<glm::mat4> bent_palette(const Skeleton& sk) {
  std::vector<Transform> pose = bind_pose(sk);
  for (size_t j = 1; j < pose.size(); ++j) {
    pose[j].rotation = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1.0f, 0.5f * static_cast<float>(j), 0.2f)));
  }
  std::vector<glm::mat4> model(kJointCount);
  LocalToModelJob{sk.parents(), pose, glm::mat4(1.0f), model}.run();
  std::vector<glm::mat4> palette(kJointCount);
  SkinningPaletteJob{model, sk.inverse_bind_model(), palette}.run();
  return palette;
}

}  // namespace

SkinBenchData random_skin_data(size_t vertices) {
  SkinBenchData d;
  const Skeleton sk;
  d.palette = bent_palette(sk);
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

SkinBenchData performer_skin_data(int segments) {
  SkinBenchData d;
  const Skeleton sk;
  MeshDetail detail;
  detail.segments = segments;
  SkinnedMesh m = build_performer_mesh(sk, detail);
  d.palette = bent_palette(sk);
  d.positions = std::move(m.positions);
  d.normals = std::move(m.normals);
  d.joints = std::move(m.joints);
  d.weights = std::move(m.weights);
  d.out_positions.resize(d.positions.size());
  d.out_normals.resize(d.positions.size());
  return d;
}

SkinningJob skinning_job(SkinBenchData& d) {
  return SkinningJob{.palette = d.palette,
                     .positions = d.positions,
                     .normals = d.normals,
                     .joints = d.joints,
                     .weights = d.weights,
                     .out_positions = d.out_positions,
                     .out_normals = d.out_normals};
}

SkinnedMesh gpu_skinning_mesh(const Skeleton& skeleton) {
  return build_performer_mesh(skeleton, performer_detail_for_vertices(skeleton, 1000000));
}

std::vector<glm::mat4> demo_jump_palette(const Skeleton& skeleton) {
  const Performance performance = make_demo_performance();
  PoseSample pose;
  const auto& jumps = performance.timeline.jumps;
  const double t = jumps.empty() ? 0.5 * performance.timeline.duration() : 0.5 * (jumps[0].takeoff + jumps[0].landing);
  std::vector<glm::mat4> palette(kJointCount, glm::mat4(1.0f));
  if (sample_pose(performance, skeleton, t, pose)) SkinningPaletteJob{pose.model, skeleton.inverse_bind_model(), palette}.run();
  return palette;
}

CostumeFixture demo_costume(const Performance& performance, const Skeleton& skeleton) {
  CostumeFixture f;
  f.spec.rest_lengths.assign(8, 1.25f / 8);
  f.spec.rest_lengths.insert(f.spec.rest_lengths.end(), 4, 0.70f / 4);
  f.spec.rest_lengths.insert(f.spec.rest_lengths.end(), 3, 0.1f);
  f.spec.pinned = {0, 8, 12};
  const double end = performance.timeline.duration();
  f.drive = [&performance, &skeleton, end](double s) {
    PoseSample pose;
    sample_pose(performance, skeleton, std::clamp(s, 0.0, end), pose);
    const glm::vec3 pelvis(pose.model[joint::pelvis][3]), neck(pose.model[joint::neck][3]), head(pose.model[joint::head][3]);
    glm::vec3 forward(pose.model[joint::pelvis][2]);
    forward.y = 0.0f;
    forward = glm::length(forward) > 1e-6f ? glm::normalize(forward) : glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec3 lion_back = pose.lion_head.translation - 0.25f * (pose.lion_head.rotation * glm::vec3(0.0f, 0.0f, 1.0f));
    const glm::vec3 hips = pelvis - 1.1f * forward - glm::vec3(0.0f, 0.1f, 0.0f);
    const glm::vec3 shoulders = hips + 0.5f * forward;
    const glm::vec3 up(0.0f, 1.0f, 0.0f);
    CostumeDrive d;
    d.pins = {lion_back, shoulders + 0.15f * up, hips + 0.15f * up - 0.2f * forward};
    d.colliders = {{pelvis, neck, 0.14f, -forward}, {neck, head + 0.12f * up, 0.11f, up}, {hips, shoulders, 0.13f, up}};
    return d;
  };
  return f;
}

}  // namespace meihua::bench
