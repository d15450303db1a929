// `meihua plan FROM TO [--json]`, `meihua plan --jump KIND [--json]` and
// `meihua plan --hand FROM TO [--json]`: the poser sequence of one action, planned
// through the shipped Stance Action Graph (or the hand graph).
#include "app/command.h"
#include "core/choreography/action_graph.h"

#include <cstdio>

namespace meihua::app {
namespace {

struct PlanOptions {
  std::vector<std::string> actions;
  std::string jump;
  bool hand = false;
  bool json = false;
};

nlohmann::json plan_json(const ActionGraph& graph, const std::vector<int>& nodes) {
  nlohmann::json seq = nlohmann::json::array();
  for (int n : nodes) {
    const GraphNode& node = graph.nodes[static_cast<size_t>(n)];
    if (node.posers.size() == 1) {
      seq.push_back(format_graph_poser(node.posers[0]));
      continue;
    }
    nlohmann::json group = nlohmann::json::array();
    for (const GraphPoser& p : node.posers) group.push_back(format_graph_poser(p));
    seq.push_back(group);
  }
  return {{"sequence", seq}};
}

int run_plan(const PlanOptions& o) {
  const ActionGraph& graph = o.hand ? hand_graph() : stance_graph();
  std::vector<int> nodes;
  if (!o.jump.empty()) {
    if (!o.actions.empty()) throw CommandError(kExitUsage, "plan: give either FROM TO or --jump KIND, not both");
    if (o.hand) throw CommandError(kExitUsage, "plan: --jump plans a stance action; drop --hand");
    if (auto err = plan_jump(graph, o.jump, &nodes)) throw CommandError(kExitUsage, "plan: " + err->message);
  } else {
    if (o.actions.size() != 2) {
      throw CommandError(kExitUsage, "plan: give two actions FROM TO (e.g. `meihua plan AS4 AS4`) or --jump standing");
    }
    Error err;
    PlanJob job{&graph, o.actions[0], o.actions[1], &nodes, &err};
    if (!job.run()) throw CommandError(kExitUsage, "plan: " + err.message);
  }
  if (o.json) {
    print_json(plan_json(graph, nodes));
  } else {
    std::printf("%s\n", format_plan(graph, nodes).c_str());
  }
  return kExitOk;
}

const bool registered = register_command({"plan", "Plan one action's poser sequence through the Stance Action Graph",
    [](CLI::App& sub) {
      auto o = std::make_shared<PlanOptions>();
      sub.add_option("actions", o->actions, "FROM TO: the configuration (A_from, A_to), e.g. AS4 AS4");
      sub.add_option("--jump", o->jump, "Plan a jump instead (e.g. standing)");
      sub.add_flag("--hand", o->hand, "Plan through the hand graph (HA1 ...)");
      sub.add_flag("--json", o->json, "Print {\"sequence\": [...]}, concurrent posers as inner arrays");
      return [=] { return run_plan(*o); };
    }, 40});

}  // namespace
}  // namespace meihua::app
