// `meihua bench` section "skin_cpu": CPU skinning of 1 M vertices with 4 influences
// each (positions + normals) on one core, the CPU reference the GPU pass is held to.
//   cpu_skin_verts_per_s       LBS, the fastest path this machine has
//   cpu_skin_dqs_verts_per_s   dual-quaternion skinning
//   cpu_skin_simd              1 when the fastest path is AVX2 + FMA
//   performer_mesh_build_ms    build_performer_mesh at ~200 k vertices (segments 104)
// Each figure is the median of several timed runs after a warm-up run, timed on the
// thread's CPU clock: a rate per second of one core's work, which a busy shared machine
// (other processes taking turns on the core) does not distort. Google Benchmark's
// items_per_second (bench/bench_core_skinning.cc) is measured the same way.
#include "app/command.h"
#include "perf/fixtures.h"
#include "perf/timing.h"

namespace meihua::app {
namespace {

using bench::SkinBenchData;

double skin_rate(SkinBenchData& d, SkinningMethod method, int runs) {
  SkinningJob job = bench::skinning_job(d);
  job.method = method;
  if (!job.validate()) throw CommandError(kExitFailure, "bench skin_cpu: the skinning job refused its own test data");
  const double s = bench::median_seconds(runs, [&] { job.run(); });
  return static_cast<double>(d.positions.size()) / s;
}

const bool registered = register_bench("skin_cpu", [](nlohmann::json& report, const BenchOptions& options) {
  const int runs = options.quick ? 3 : 9;
  SkinBenchData data = bench::random_skin_data(size_t{1} << 20);
  report["cpu_skin_verts_per_s"] = skin_rate(data, SkinningMethod::lbs, runs);
  report["cpu_skin_dqs_verts_per_s"] = skin_rate(data, SkinningMethod::dqs, runs);
  report["cpu_skin_simd"] = skinning_has_simd() ? 1 : 0;
  const Skeleton sk;
  MeshDetail detail;
  detail.segments = 104;
  size_t vertices = 0;
  const double build = bench::median_seconds(options.quick ? 1 : 3, [&] { vertices = build_performer_mesh(sk, detail).vertex_count(); });
  report["performer_mesh_build_ms"] = build * 1e3;
  report["performer_mesh_build_vertices"] = vertices;
}, 40);

}  // namespace
}  // namespace meihua::app
