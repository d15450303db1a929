// meihua core: CPU skinning, the reference of the GPU skinning pass (docs/design.md §8.2).
//
// The skinning matrix of joint j is palette[j] = model[j] * inverse_bind[j]: it takes
// a bind-pose (model space) point to the animated pose's model space (which is world
// space when the pelvis carries the world placement, see rig.h). Vertex inputs are
// the arrays of a SkinnedMesh (mesh.h): up to 4 influences per vertex.
//
//   LBS  p' = (sum_i w_i P[j_i]) p,           n' = normalize(3x3 of that) n
//   DQS  each P[j] as a unit dual quaternion q_j; b = sum_i w_i s_i q_{j_i} with
//        s_i = +-1 so every q_{j_i} lies in the hemisphere of q_{j_0} (antipodality);
//        b /= |real(b)|; p' = b p b*, n' = normalize(real(b) n real(b)*).
//
// DQS assumes rigid palette matrices (rotation + translation; any scale or shear is
// dropped when a matrix becomes a dual quaternion). LBS takes any affine palette; its
// normals use the blended 3x3 directly (exact for rigid palettes).
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/type_precision.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

namespace meihua {

// palette[j] = model[j] * inverse_bind[j], for every j.
struct SkinningPaletteJob {
  std::span<const glm::mat4> model;         // required: per joint, animated model space
  std::span<const glm::mat4> inverse_bind;  // required: per joint, same size as model
                                            // (Skeleton::inverse_bind_model())
  std::span<glm::mat4> palette;             // output, caller-owned, size >= model.size()

  bool validate() const;  // sizes agree, at least one joint
  bool run() const;       // false (nothing written) when validate() fails
};

enum class SkinningMethod : uint8_t {
  lbs,  // linear blend skinning (matrix palette)
  dqs,  // dual-quaternion skinning (no candy-wrapper collapse under twist)
};

enum class SkinningPath : uint8_t {
  fastest,  // AVX2 + FMA when the CPU has it (x86-64, checked once at run time),
            // else the scalar loop; equal to the scalar path to ~1e-6
  scalar,   // plain C++ loop, the same on every machine (tests compare the two)
};

// True when SkinningPath::fastest runs the AVX2 + FMA code on this machine.
bool skinning_has_simd();

// Skins vertices [0, positions.size()) of a mesh. run() never allocates, so it can run
// every frame on caller-owned buffers; it is safe to call from several threads on
// disjoint output ranges (split the input spans the same way).
struct SkinningJob {
  SkinningMethod method = SkinningMethod::lbs;
  SkinningPath path = SkinningPath::fastest;

  std::span<const glm::mat4> palette;      // required: skinning matrices, 1..256 joints
  std::span<const glm::vec3> positions;    // required: bind pose, model space
  std::span<const glm::vec3> normals;      // optional: empty = skin positions only;
                                           // else one per vertex (unit)
  std::span<const glm::u8vec4> joints;     // required: one per vertex, every index
                                           // < palette.size() (also for 0 weights)
  std::span<const glm::vec4> weights;      // required: one per vertex, >= 0, sum 1;
                                           // a zero weight adds nothing (slots 2-3
                                           // of zero are skipped)
  std::span<glm::vec3> out_positions;      // output: size >= positions.size()
  std::span<glm::vec3> out_normals;        // output when normals are given: size >=
                                           // positions.size(); unit (zero stays zero)

  // Checks sizes and that every joint index is < palette.size() (a vectorised scan
  // of `joints`). Outputs must not overlap inputs.
  bool validate() const;
  // False (and nothing written) when validate() fails.
  bool run() const;
};

}  // namespace meihua
