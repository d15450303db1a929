// meihua export: the performer's motion as BVH (Biovision hierarchy), the skeleton
// format most animation tools read.
//
// HIERARCHY: the 21 joints under their snake_case names (`meihua rig`), the root
// `pelvis` at OFFSET 0 with 6 channels (Xposition Yposition Zposition Zrotation
// Xrotation Yrotation), every other joint at its bind offset from its parent with 3
// channels (Zrotation Xrotation Yrotation), and an End Site past the head (crown), the
// wrists (fingertips) and the toes. MOTION: one line per frame at the chosen rate, the
// root's world position then each joint's rotation in the order the joints appear.
//
// Conventions: a joint's rotation is R = Rz(z) * Rx(x) * Ry(y) (ZXY: the channels in the
// order they are listed, applied to the child's frame), angles in degrees, relative to
// the bind pose (a T-pose facing +Z, +Y up, left side +X; every bind rotation is the
// identity, so the offsets alone are the rest pose). A joint's world transform is its
// parent's times translate(OFFSET) times R; the root's is translate(position) times R.
// Positions and offsets in metres (--units m) or centimetres (cm). Angles are unwrapped
// from frame to frame (no 360 degree jumps). The lion head is a prop, not a joint: it is
// not in the BVH (the glTF export carries it).
#pragma once

#include "core/error.h"
#include "core/performance.h"

#include <functional>
#include <optional>
#include <string>

namespace meihua {

// The most frames one BVH export writes (about 640 bytes of text each).
constexpr int kMaxBvhFrames = 1000000;

struct BvhExportOptions {
  double start = 0.0;          // performance seconds of frame 0
  double end = -1.0;           // last time (< 0: the end of the performance)
  double fps = 30.0;           // frames per second, (0, 1000]
  bool centimetres = false;    // units of positions and offsets: cm instead of m
  std::function<void(double)> progress;  // fraction done, [0, 1]
};

struct BvhExportReport {
  int frames = 0;
  size_t bytes = 0;
  double max_error = 0.0;      // metres: joint positions rebuilt from the written numbers vs the sampler
  double max_error_time = 0.0; // seconds from frame 0
  int max_error_joint = -1;
};

std::optional<Error> build_bvh(const Performance& performance, const BvhExportOptions& options, std::string& text,
                                     BvhExportReport* report = nullptr);
// Builds and writes atomically (no partial file is ever left).
std::optional<Error> export_bvh(const Performance& performance, const std::string& path,
                                      const BvhExportOptions& options, BvhExportReport* report = nullptr);

}  // namespace meihua
