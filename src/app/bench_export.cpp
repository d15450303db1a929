// `meihua bench` section "export": writing the built-in demo as glTF and BVH.
//   export_demo_ms        `meihua export --gltf demo.glb` without the printing: the whole
//                         demo sampled, keyed with the default (linear: a key every
//                         frame at the demo's fps), its error measured, the meshes built at the default
//                         detail, serialised and saved (temporary file + fsync + rename)
//   export_demo_glb_bytes the size of that file
//   export_demo_max_error_mm  its largest joint error against the sampler
//   export_demo_bvh_ms    the same for `--bvh demo.bvh`
// Median of several runs after a warm-up, in thread CPU time (the fsync's wait for the
// disk is not in it).
#include "perf/timing.h"
#include "app/command.h"
#include "core/choreography/demo_performance.h"
#include "export/export_bvh.h"
#include "export/export_gltf.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>

namespace meihua::app {
namespace {

void bench_export(nlohmann::json& report, const BenchOptions& options) {
  const Performance demo = make_demo_performance();
  const int runs = options.quick ? 1 : 5;
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  const std::string glb = (dir / ("meihua_bench_export_" + std::to_string(::getpid()) + ".glb")).string();
  const std::string bvh = (dir / ("meihua_bench_export_" + std::to_string(::getpid()) + ".bvh")).string();
  GltfExportOptions g;
  g.bake.fps = demo.fps;
  GltfExportReport gr;
  std::string error;
  const double gltf_s = bench::median_seconds(runs, [&] {
    if (auto err = export_gltf(demo, glb, g, &gr)) error = err->message;
  });
  BvhExportOptions b;
  b.fps = demo.fps;
  const double bvh_s = bench::median_seconds(runs, [&] {
    if (auto err = export_bvh(demo, bvh, b)) error = err->message;
  });
  std::filesystem::remove(glb);
  std::filesystem::remove(bvh);
  if (!error.empty()) throw CommandError(kExitFailure, "bench export: " + error);
  report["export_demo_ms"] = gltf_s * 1e3;
  report["export_demo_glb_bytes"] = gr.bytes;
  report["export_demo_max_error_mm"] = gr.bake.max_error * 1e3;
  report["export_demo_bvh_ms"] = bvh_s * 1e3;
}

const bool registered = register_bench("export", bench_export, 60);

}  // namespace
}  // namespace meihua::app
