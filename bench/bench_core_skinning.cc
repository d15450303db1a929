// CPU skinning speed: LBS and DQS on 1 M vertices with 4 influences each (positions +
// normals), one core; items_per_second is vertices per second. Also the performer mesh
// at ~200 k vertices (segments 104, mostly 1-2 influences).
#include "perf/fixtures.h"

#include <benchmark/benchmark.h>

#include <vector>

namespace {

using namespace meihua;

using Data = bench::SkinBenchData;

// 1 M vertices, 4 random influences each over the 21-joint palette of a posed skeleton.
// (Mutable: the jobs write the outputs it holds.)
Data& four_influences() {
  static Data data = bench::random_skin_data(size_t{1} << 20);
  return data;
}

void skin(benchmark::State& state, Data& d, SkinningMethod method, SkinningPath path) {
  SkinningJob job = bench::skinning_job(d);
  job.method = method;
  job.path = path;
  for (auto _ : state) {
    if (!job.run()) state.SkipWithError("skinning job refused its input");
    benchmark::DoNotOptimize(job.out_positions.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(d.positions.size()));
}

void BM_LbsFast1M(benchmark::State& s) { skin(s, four_influences(), SkinningMethod::lbs, SkinningPath::fastest); }
void BM_LbsScalar1M(benchmark::State& s) { skin(s, four_influences(), SkinningMethod::lbs, SkinningPath::scalar); }
void BM_Dqs1M(benchmark::State& s) { skin(s, four_influences(), SkinningMethod::dqs, SkinningPath::fastest); }
BENCHMARK(BM_LbsFast1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_LbsScalar1M)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Dqs1M)->Unit(benchmark::kMillisecond);

// validate() scans every joint index; its share of a skinning pass.
void BM_Validate1M(benchmark::State& state) {
  Data& d = four_influences();
  const SkinningJob job = bench::skinning_job(d);
  for (auto _ : state) benchmark::DoNotOptimize(job.validate());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(d.positions.size()));
}
BENCHMARK(BM_Validate1M)->Unit(benchmark::kMillisecond);

Data& performer() {
  static Data data = bench::performer_skin_data(104);
  return data;
}

void BM_LbsPerformer(benchmark::State& s) { skin(s, performer(), SkinningMethod::lbs, SkinningPath::fastest); }
void BM_DqsPerformer(benchmark::State& s) { skin(s, performer(), SkinningMethod::dqs, SkinningPath::fastest); }
BENCHMARK(BM_LbsPerformer)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_DqsPerformer)->Unit(benchmark::kMillisecond);

void BM_BuildPerformerMesh(benchmark::State& state) {
  const Skeleton sk;
  MeshDetail detail;
  detail.segments = static_cast<int>(state.range(0));
  size_t vertices = 0;
  for (auto _ : state) {
    SkinnedMesh m = build_performer_mesh(sk, detail);
    vertices = m.vertex_count();
    benchmark::DoNotOptimize(m.positions.data());
  }
  state.counters["vertices"] = static_cast<double>(vertices);
}
BENCHMARK(BM_BuildPerformerMesh)->Arg(18)->Arg(32)->Arg(104)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
