// Google Benchmark: planning one action through the Stance Action Graph, one poser key,
// and regenerating the whole demo routine (what the editor pays when a routine item changes).
#include "core/choreography/action_graph.h"
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/choreography/posers.h"

#include <benchmark/benchmark.h>

namespace meihua {
namespace {

void BM_PlanAS4AS4(benchmark::State& state) {
  const ActionGraph& g = stance_graph();
  std::vector<int> nodes;
  for (auto _ : state) {
    PlanJob job{&g, "AS4", "AS4", &nodes, nullptr};
    benchmark::DoNotOptimize(job.run());
  }
}
BENCHMARK(BM_PlanAS4AS4);

void BM_PoserPT3(benchmark::State& state) {
  const Skeleton sk;
  const std::vector<Pole> poles = {Pole{0, {-0.35f, 0.0f}, 1.2f, 0.15f}, Pole{1, {0.35f, 0.0f}, 1.3f, 0.15f},
                                   Pole{2, {0.30f, 0.70f}, 1.4f, 0.15f}};
  PoseState st;
  st.feet[0] = {poles[1].top() + glm::vec3(0, 0.3f, 0), 0.0f, -1};
  st.feet[1] = {poles[0].top(), 0.0f, 0};
  st.pelvis = {-0.1f, 1.85f, 0.0f};
  st.support = Side::right;
  Key key;
  TrackId track;
  for (auto _ : state) {
    PoserJob job;
    job.skeleton = &sk;
    job.poles = poles;
    job.state = &st;
    job.poser = Poser::PT3;
    job.target_pole = 2;
    job.key = &key;
    job.track = &track;
    benchmark::DoNotOptimize(job.run());
  }
}
BENCHMARK(BM_PoserPT3);

void BM_GenerateDemo(benchmark::State& state) {
  const Performance routine = make_demo_routine();
  const Skeleton sk;
  size_t keys = 0;
  for (auto _ : state) {
    Performance p = routine;
    benchmark::DoNotOptimize(generate_timeline(p, sk));
    keys = p.timeline.key_count();
  }
  state.counters["keys"] = static_cast<double>(keys);
}
BENCHMARK(BM_GenerateDemo)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace meihua

BENCHMARK_MAIN();
