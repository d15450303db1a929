// libFuzzer harness: the Stance Action Graph / hand graph loader on arbitrary bytes. A
// graph it accepts must also plan: every declared action from every declared action
// gets back to the start node (the loader promises it, so planning must not fail).
#include "core/choreography/action_graph.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  meihua::ActionGraph graph;
  if (meihua::load_action_graph(text, "fuzz_graph.json", &graph)) return 0;
  const size_t n = std::min<size_t>(graph.actions.size(), 8);
  for (size_t a = 0; a < n; ++a) {
    for (size_t b = 0; b < n; ++b) {
      std::vector<int> nodes;
      meihua::Error error;
      meihua::PlanJob job{&graph, graph.actions[a].id, graph.actions[b].id, &nodes, &error};
      if (!job.run()) {
        std::fprintf(stderr, "an accepted graph does not plan %s -> %s: %s\n", graph.actions[a].id.c_str(),
                     graph.actions[b].id.c_str(), error.message.c_str());
        std::abort();
      }
    }
  }
  return 0;
}
