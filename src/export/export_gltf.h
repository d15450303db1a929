// meihua export: a performance as a glTF 2.0 asset (.glb binary or .gltf text with the
// buffer embedded), written through tinygltf.
//
// What is in it (docs/export.md has the details):
//   - nodes: the 21 joints under their snake_case names (`meihua rig`), parented like the
//     skeleton, each at its bind offset; `performer`, the skinned mesh (POSITION, NORMAL,
//     JOINTS_0, WEIGHTS_0, one primitive and one material per costume colour) with its skin
//     (the joints, their inverse bind matrices, skeleton root `pelvis`); `lion_head`, the
//     prop (vertex colours) placed in world space; `stage` with one `pole_<id>` per pole
//     and the `floor_mat` under the poles.
//   - one animation, `performance`: every joint's rotation, the pelvis's translation and
//     the lion head's translation and rotation (export_anim.h says how they are keyed).
// Spaces: glTF's own: metres, +Y up, the performer faces +Z in the bind pose, left is +X;
// the scene root is the stage's world space. Times: seconds from the first exported frame.
#pragma once

#include "core/error.h"
#include "export/export_anim.h"

#include <string>

namespace meihua {

struct GltfExportOptions {
  BakeOptions bake;          // range, rate, interpolation, progress
  int lod = 32;              // segments around each ring of the performer and the lion head, [6, 512]
  bool binary = true;        // .glb; false: .gltf (JSON, the buffer as a data URI)
};

struct GltfExportReport {
  AnimationBake bake;        // curves, what was baked, the largest error
  size_t bytes = 0;          // size of the file
  size_t performer_vertices = 0, performer_triangles = 0;
  size_t materials = 0;
  size_t keys = 0;           // keys over every curve
};

// Builds the asset in memory. nullopt on success (`bytes` holds the file), else why not.
std::optional<Error> build_gltf(const Performance& performance, const GltfExportOptions& options,
                                      std::string& bytes, GltfExportReport* report = nullptr);

// Builds and writes it to `path` atomically (a temporary file renamed over `path`: an
// export that fails leaves no partial file and any old file untouched).
std::optional<Error> export_gltf(const Performance& performance, const std::string& path,
                                       const GltfExportOptions& options, GltfExportReport* report = nullptr);

}  // namespace meihua
