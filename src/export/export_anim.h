// meihua export: the performance's motion as keyed curves, the way glTF animates nodes.
//
// What is animated: the translation of the root joint (pelvis), the rotation of every
// joint (local to its parent, as the skeleton's nodes carry them), and the lion head's
// translation and rotation in world space. Every other joint translation is its bind
// offset (bones never stretch), so these curves give the whole pose.
//
// Keys where they are exact, samples where they are not. The time line is cut at every
// key time of every track (the pose is smooth between them, its slope may jump at them);
// `automatic` then fits one cubic Hermite piece (glTF CUBICSPLINE: value and slope at
// both ends, linear in time) over the longest run of those cuts it matches to within the
// tolerance at every check point, and bakes the rest: a key at every frame (and at every
// cut), each with the curve's own left and right slope, so the Hermite pieces between
// frames follow the motion far more closely than straight lines would. `cubicspline`
// bakes everywhere the same way; `linear` bakes values only (glTF LINEAR: lerp for
// translations, slerp for rotations).
//
// Check points are every key time of the bake and the midpoint between each two, so the
// error reported covers what a viewer shows between frames, not only at them. Errors are
// world-space joint positions (and the lion head's origin) against SamplePoseJob, metres.
//
// Times are seconds from the start of the exported range (the first exported frame is
// time 0); curve times are float, as the file stores them, and the error is measured
// with those floats.
#pragma once

#include "core/error.h"
#include "core/performance.h"
#include "core/anim/rig.h"

#include <glm/glm.hpp>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meihua {

enum class KeyInterpolation : uint8_t { automatic, linear, cubicspline };
// "auto", "linear", "cubicspline".
std::string_view key_interpolation_name(KeyInterpolation k);
std::optional<KeyInterpolation> parse_key_interpolation(std::string_view name);

// Curve targets: joints 0..kJointCount-1, then the lion head.
constexpr int kLionHeadTarget = kJointCount;

struct AnimCurve {
  enum class Path : uint8_t { translation, rotation };
  Path path = Path::rotation;
  int target = 0;             // joint index, or kLionHeadTarget
  bool cubic = false;         // CUBICSPLINE (per key: in-tangent, value, out-tangent) or LINEAR
  std::vector<float> times;   // seconds from the start of the export, strictly increasing
  std::vector<glm::vec4> values;  // LINEAR: one per key; CUBICSPLINE: three per key.
                                  // Translations use xyz (w = 0); rotations are
                                  // quaternions (x, y, z, w), values unit, tangents per second.
};

// glTF's evaluation of a curve at time t: clamped to the first / last key outside its
// range; LINEAR lerps (translation) or slerps (rotation); CUBICSPLINE is the Hermite
// piece, normalised for rotations.
glm::vec4 evaluate_curve(const AnimCurve& curve, float t);

struct TimeSpan {
  double start = 0.0, end = 0.0;  // seconds, export time
};

struct CurveReport {
  int exact_pieces = 0;         // two-key Hermite pieces that match to the tolerance
  std::vector<TimeSpan> baked;  // merged spans keyed at every frame
};

struct BakeOptions {
  double start = 0.0;           // seconds of the performance: the first exported time
  double end = -1.0;            // the last one; < 0 = the end of the performance
  double fps = 30.0;            // bake rate, frames per second, (0, 1000]
  // linear (the default): a key at every frame, which every importer plays as written;
  // automatic: exact cubic-spline pieces where they match, which Blender's importer does
  // not play the way the glTF specification defines them (docs/export.md).
  KeyInterpolation interpolation = KeyInterpolation::linear;
  double tolerance = 1e-4;      // metres: what `automatic` accepts as exact
  // Called now and then with the fraction done, in [0, 1].
  std::function<void(double)> progress;
};

struct AnimationBake {
  double duration = 0.0;             // seconds of the exported range
  int frames = 0;                    // frames of the range at the bake rate
  std::vector<AnimCurve> curves;     // pelvis translation, 21 joint rotations, lion head
                                     // translation and rotation, in that order
  std::vector<CurveReport> reports;  // one per curve
  size_t check_points = 0;
  double max_error = 0.0;            // metres, over every check point, joint and the lion head
  double max_error_time = 0.0;       // export time where it is largest
  int max_error_target = -1;         // joint index or kLionHeadTarget
};

// The most frames (and key times) one bake takes: about 2.4 kB of samples each.
constexpr int kMaxBakeFrames = 200000;

// Samples the performance and keys the curves. nullopt on success, else why not (a bad
// range or rate; nothing is written to `out` then).
std::optional<Error> bake_animation(const Performance& performance, const Skeleton& skeleton,
                                          const BakeOptions& options, AnimationBake& out);

// The frame range [first, last] at `fps` as performance seconds, checked against the
// performance's length: "" on success, else the one-line reason. last < 0 = the last frame.
std::string frame_range_seconds(const Performance& performance, double fps, int64_t first, int64_t last, double& start,
                                double& end);

}  // namespace meihua
