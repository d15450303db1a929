// meihua perf: the inputs every benchmark times, so `meihua bench` and the
// Google Benchmark binaries in bench/ measure the same work (docs/design.md §9.1).
// Core types only; the GPU fixtures are in gpu_timer.h.
#pragma once

#include "core/anim/costume.h"
#include "core/anim/easing.h"
#include "core/anim/ik.h"
#include "core/mesh/mesh.h"
#include "core/performance.h"
#include "core/anim/rig.h"
#include "core/anim/skinning.h"

#include <cstdint>
#include <functional>
#include <vector>

namespace meihua::bench {

// `count` time fractions uniform in [0, 1) (seeded), for ease evaluations.
std::vector<float> ease_fractions(size_t count, uint32_t seed);
// Typical handle pairs: ease-in-out, ease-in, (0.2, 0.7), ease-out.
std::vector<Ease> typical_eases();

// Goals the timeline produces for one limb of the bind-pose skeleton: reachable (65-95 %
// of the reach), the end joint continuing the lower bone, so limits rarely bind.
// `wild` turns every end orientation 2.5 rad about +Z: past the end joint's limits, so no
// swivel satisfies them.
struct IkGoals {
  Limb limb = Limb::left_leg;
  glm::mat4 parent{1.0f};  // bind model matrix of the limb's parent
  std::vector<glm::vec3> positions;
  std::vector<glm::quat> rotations;
};
IkGoals natural_ik_goals(const Skeleton& skeleton, Limb limb, int count, bool wild = false);
// A limb job for `goals` (limb and parent set, goal i left for the caller) over `pose`
// (a bind pose of kJointCount), with or without the default limits, reporting to `result`.
LimbIkJob ik_job(const Skeleton& skeleton, const IkGoals& goals, std::span<Transform> pose, bool limits,
                 IkResult* result);

// A bind pose with every joint turned a little (seeded): forward kinematics input.
std::vector<Transform> bent_pose(const Skeleton& skeleton, uint32_t seed);

// `count` times uniform in [0, duration) (seeded).
std::vector<double> random_times(double duration, size_t count, uint32_t seed);
// Every frame time of a performance at its fps.
std::vector<double> frame_times(const Performance& performance);

// CPU skinning input: a palette, vertices with up to 4 influences, and outputs sized to
// match (the jobs write them, hence mutable).
struct SkinBenchData {
  std::vector<glm::mat4> palette;  // the skeleton in a fixed bent pose
  std::vector<glm::vec3> positions, normals, out_positions, out_normals;
  std::vector<glm::u8vec4> joints;
  std::vector<glm::vec4> weights;
};
// `vertices` random vertices, 4 random influences each over the 21-joint palette,
// weights summing to 1.
SkinBenchData random_skin_data(size_t vertices);
// The performer mesh at `segments` around each part (mostly 1-2 influences), same palette.
SkinBenchData performer_skin_data(int segments);
// A skinning job over `d` (method and path left at their defaults).
SkinningJob skinning_job(SkinBenchData& d);

// The ~1 M-vertex performer mesh the GPU skinning figures use, and the palette of the
// built-in demo at the middle of its first jump.
SkinnedMesh gpu_skinning_mesh(const Skeleton& skeleton);
std::vector<glm::mat4> demo_jump_palette(const Skeleton& skeleton);

// The lion costume's cloth chain over the demo: 8 links from the back of the lion head to a
// tail dancer's shoulders, 4 over its back to its hips, 3 of tail; pinned at the lion head,
// the shoulders and the hips. The demo has one dancer, so the tail dancer is a stand-in:
// its back level, 1.1 m behind the head dancer's pelvis along the heading. Capsules: the
// head dancer's torso and head, the stand-in's back. The drive samples the demo's pose.
struct CostumeFixture {
  CostumeChainSpec spec;
  std::function<CostumeDrive(double)> drive;
};
CostumeFixture demo_costume(const Performance& performance, const Skeleton& skeleton);

}  // namespace meihua::bench
