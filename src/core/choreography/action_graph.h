// meihua core: the Stance Action Graph and the hand graph (docs/design.md §3) as data,
// and their traversal.
//
// A graph is a cyclic directed graph whose nodes are posers (or groups of posers that
// act at one time, e.g. {PF1(L), PF1(R), PT3} in a jump). An action is a configuration
// (A_from, A_to) of two stance actions (AS1, AS2, ...); every edge lists the
// configurations it serves, `*` matching any action, and a priority. Planning an action
// starts at the graph's start node (PT1 for the stance graph), follows at every node
// the highest-priority out-edge that serves the configuration, and ends when it is back
// at the start node. The file format is documented in docs/choreography.md.
#pragma once

#include "core/error.h"
#include "core/anim/rig.h"
#include "core/anim/timeline.h"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meihua {

// One poser of a node: "PT3", or a foot poser pinned to one foot, "PF1(L)" / "PF1(R)".
// Without a side a foot poser acts on the free foot and a hand poser on both hands.
struct GraphPoser {
  Poser poser = Poser::PT1;
  std::optional<Side> side;
};
std::string format_graph_poser(const GraphPoser& p);
std::optional<GraphPoser> parse_graph_poser(std::string_view token);

struct GraphAction {
  std::string id;    // "AS4"
  std::string name;  // "triangle step"
  std::string doc;
};

struct GraphNode {
  std::string id;                        // unique, e.g. "PF1.clear"
  std::vector<GraphPoser> posers;        // one, or several acting at one time
  std::map<std::string, float> params;   // poser parameters this node always uses
  std::string doc;
};

struct GraphConfig {
  std::string from = "*", to = "*";  // action ids or "*"
  bool matches(std::string_view a_from, std::string_view a_to) const;
};

struct GraphEdge {
  int from = -1, to = -1;  // node indices
  int priority = 0;        // higher goes first
  std::vector<GraphConfig> serves;
  bool serves_config(std::string_view a_from, std::string_view a_to) const;
};

struct ActionGraph {
  std::string file;   // where it came from (for messages), e.g. "stance_graph.json"
  std::string kind;   // "stance" or "hand"
  std::vector<GraphAction> actions;
  std::vector<GraphNode> nodes;
  std::vector<GraphEdge> edges;
  int start = -1;                             // node index where every action starts and ends
  std::map<std::string, std::string> jumps;   // jump kind ("standing") -> action id

  const GraphAction* find_action(std::string_view id) const;
  int find_node(std::string_view id) const;  // -1 if none
  // The edge taken from `node` for (a_from, a_to), or -1 when no edge serves it. Ties
  // cannot happen in a loaded graph (loading rejects them).
  int next_edge(int node, std::string_view a_from, std::string_view a_to) const;
};

// Parses and checks a graph file. Returns the error (one line naming `file_name` and
// the node, edge or field) or std::nullopt with `*out` filled. Rejected: malformed
// JSON, a wrong format name or version, missing or mistyped fields, duplicate ids, an
// unknown poser, node or action, a node parameter none of its posers has (or out of
// range), and, for every configuration of two declared actions,
// a node with two serving out-edges of equal top priority (an unbreakable tie) or a
// traversal that cannot get back to the start node (dead end or endless loop).
std::optional<Error> load_action_graph(std::string_view json_text, std::string_view file_name,
                                             ActionGraph* out);

// The shipped graphs (data/stance_graph.json, data/hand_graph.json, embedded at build
// time), loaded and checked once on first use. A shipped file that does not load is a
// build defect: a failed MEIHUA_CHECK (core/check.h) with the loader's message.
const ActionGraph& stance_graph();
const ActionGraph& hand_graph();

// Plans one action: the node indices from the start node back to it (both included).
struct PlanJob {
  const ActionGraph* graph = nullptr;  // required
  std::string from;                    // A_from: an action id of the graph
  std::string to;                      // A_to: an action id of the graph
  std::vector<int>* nodes = nullptr;   // output, caller-owned; cleared first
  Error* error = nullptr;              // optional: why validate()/run() failed

  bool validate() const;
  bool run() const;
};

// The jump proper of a jump kind (graph "jumps", e.g. "standing"): the plan of (A, A)
// for its action A without the start node at either end, i.e. docs/design.md §6.3's
// PT2 {PF1(L) PF1(R) PT3} x3 PT3. Returns the error (unknown kind) or nullopt.
std::optional<Error> plan_jump(const ActionGraph& graph, std::string_view kind, std::vector<int>* nodes);

// "PT1 PT2 {PF1(L) PF1(R) PT3} PT3": a node of one poser as its token, a group in braces.
std::string format_plan(const ActionGraph& graph, const std::vector<int>& nodes);

}  // namespace meihua
