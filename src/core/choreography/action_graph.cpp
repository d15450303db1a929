#include "core/choreography/action_graph.h"

#include "core/check.h"
#include "core/embedded.h"
#include "core/choreography/posers.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <set>

namespace meihua {
namespace {

using nlohmann::json;

constexpr std::string_view kGraphFormat = "meihua-action-graph";
constexpr int kGraphVersion = 1;

std::string in_quotes(std::string_view s) {
  std::string q;
  q.reserve(s.size() + 2);
  q += '"';
  q += s;
  q += '"';
  return q;
}

// Reads a required string member into *out, or says which is missing.
std::optional<Error> get_string(const json& obj, const char* key, const std::string& where, std::string* out) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_string()) return where + ": missing " + in_quotes(key) + " (a string)";
  *out = it->get<std::string>();
  return std::nullopt;
}

std::string edge_label(const ActionGraph& g, size_t e) {
  const GraphEdge& edge = g.edges[e];
  return "edges[" + std::to_string(e) + "] (" + g.nodes[static_cast<size_t>(edge.from)].id + " -> " +
         g.nodes[static_cast<size_t>(edge.to)].id + ")";
}

std::optional<Error> check_traversals(const ActionGraph& g) {
  const std::string& f = g.file;
  // Every configuration of two declared actions must plan without ties and come back.
  for (const GraphAction& a : g.actions) {
    for (const GraphAction& b : g.actions) {
      const std::string cfg = "(" + a.id + ", " + b.id + ")";
      // Ties: at every node, not only the visited ones, so a file is wrong as a whole.
      for (size_t n = 0; n < g.nodes.size(); ++n) {
        int best = -1, best_priority = 0;
        for (size_t e = 0; e < g.edges.size(); ++e) {
          const GraphEdge& edge = g.edges[e];
          if (edge.from != static_cast<int>(n) || !edge.serves_config(a.id, b.id)) continue;
          if (best >= 0 && edge.priority == best_priority) {
            return f + ": node " + in_quotes(g.nodes[n].id) + ": " + edge_label(g, static_cast<size_t>(best)) +
                   " and " + edge_label(g, e) + " both serve " + cfg + " with priority " +
                   std::to_string(edge.priority) + ": unbreakable tie (give them different priorities)";
          }
          if (best < 0 || edge.priority > best_priority) {
            best = static_cast<int>(e);
            best_priority = edge.priority;
          }
        }
      }
      // Deterministic walk: a node seen twice (other than the start) loops forever.
      std::vector<bool> seen(g.nodes.size(), false);
      int node = g.start;
      for (;;) {
        const int e = g.next_edge(node, a.id, b.id);
        if (e < 0) {
          return f + ": node " + in_quotes(g.nodes[static_cast<size_t>(node)].id) + " has no out-edge serving " + cfg +
                 ": the traversal cannot get back to " + g.nodes[static_cast<size_t>(g.start)].id;
        }
        node = g.edges[static_cast<size_t>(e)].to;
        if (node == g.start) break;
        if (seen[static_cast<size_t>(node)]) {
          return f + ": " + cfg + " loops through node " + in_quotes(g.nodes[static_cast<size_t>(node)].id) +
                 " (via " + edge_label(g, static_cast<size_t>(e)) + ") and never gets back to " +
                 g.nodes[static_cast<size_t>(g.start)].id;
        }
        seen[static_cast<size_t>(node)] = true;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::string format_graph_poser(const GraphPoser& p) {
  std::string s(poser_name(p.poser));
  if (p.side) s += *p.side == Side::left ? "(L)" : "(R)";
  return s;
}

std::optional<GraphPoser> parse_graph_poser(std::string_view token) {
  GraphPoser p;
  std::string_view name = token;
  if (token.size() > 3 && token.back() == ')') {
    const size_t open = token.find('(');
    if (open == std::string_view::npos) return std::nullopt;
    const std::string_view side = token.substr(open + 1, token.size() - open - 2);
    if (side == "L") {
      p.side = Side::left;
    } else if (side == "R") {
      p.side = Side::right;
    } else {
      return std::nullopt;
    }
    name = token.substr(0, open);
  }
  const auto poser = parse_poser(name);
  if (!poser || *poser == Poser::manual) return std::nullopt;
  p.poser = *poser;
  return p;
}

bool GraphConfig::matches(std::string_view a_from, std::string_view a_to) const {
  return (from == "*" || from == a_from) && (to == "*" || to == a_to);
}

bool GraphEdge::serves_config(std::string_view a_from, std::string_view a_to) const {
  for (const GraphConfig& c : serves) {
    if (c.matches(a_from, a_to)) return true;
  }
  return false;
}

const GraphAction* ActionGraph::find_action(std::string_view id) const {
  for (const GraphAction& a : actions) {
    if (a.id == id) return &a;
  }
  return nullptr;
}

int ActionGraph::find_node(std::string_view id) const {
  for (size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].id == id) return static_cast<int>(i);
  }
  return -1;
}

int ActionGraph::next_edge(int node, std::string_view a_from, std::string_view a_to) const {
  int best = -1;
  for (size_t e = 0; e < edges.size(); ++e) {
    const GraphEdge& edge = edges[e];
    if (edge.from != node || !edge.serves_config(a_from, a_to)) continue;
    if (best < 0 || edge.priority > edges[static_cast<size_t>(best)].priority) best = static_cast<int>(e);
  }
  return best;
}

namespace {
std::optional<Error> load_action_graph_unguarded(std::string_view json_text, std::string_view file_name,
                                                       ActionGraph* out) {
  const std::string f(file_name);
  if (out == nullptr) return f + ": no output graph given";
  json doc;
  try {
    doc = json::parse(json_text.begin(), json_text.end());
  } catch (const json::exception& e) {  // parse_error, and out_of_range for a number no double holds
    return f + ": malformed JSON: " + e.what();
  }
  if (!doc.is_object()) return f + ": the document must be a JSON object";

  ActionGraph g;
  g.file = f;
  std::string format;
  if (auto bad = get_string(doc, "format", f, &format)) return bad;
  if (format != kGraphFormat) return f + ": format is " + in_quotes(format) + ", expected " + in_quotes(kGraphFormat);
  const auto version = doc.find("version");
  if (version == doc.end() || !version->is_number_integer() || version->get<int>() != kGraphVersion) {
    return f + ": \"version\" must be the integer " + std::to_string(kGraphVersion);
  }
  if (auto bad = get_string(doc, "graph", f, &g.kind)) return bad;

  // Actions.
  const auto actions = doc.find("actions");
  if (actions == doc.end() || !actions->is_array() || actions->empty()) {
    return f + ": missing \"actions\" (a non-empty array of {\"id\", \"name\"})";
  }
  for (size_t i = 0; i < actions->size(); ++i) {
    const json& a = (*actions)[i];
    const std::string where = f + ": actions[" + std::to_string(i) + "]";
    if (!a.is_object()) return where + ": must be an object";
    GraphAction action;
    if (auto bad = get_string(a, "id", where, &action.id)) return bad;
    if (auto bad = get_string(a, "name", where, &action.name)) return bad;
    if (action.id.empty() || action.id == "*") return where + ": bad action id " + in_quotes(action.id);
    if (a.contains("doc") && a["doc"].is_string()) action.doc = a["doc"].get<std::string>();
    if (g.find_action(action.id)) return where + ": duplicate action " + in_quotes(action.id);
    g.actions.push_back(std::move(action));
  }

  // Nodes.
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array() || nodes->empty()) {
    return f + ": missing \"nodes\" (a non-empty array of {\"id\", \"posers\"})";
  }
  for (size_t i = 0; i < nodes->size(); ++i) {
    const json& n = (*nodes)[i];
    std::string where = f + ": nodes[" + std::to_string(i) + "]";
    if (!n.is_object()) return where + ": must be an object";
    GraphNode node;
    if (auto bad = get_string(n, "id", where, &node.id)) return bad;
    where = f + ": node " + in_quotes(node.id);
    if (g.find_node(node.id) >= 0) return where + ": duplicate node id";
    const auto posers = n.find("posers");
    if (posers == n.end() || !posers->is_array() || posers->empty()) {
      return where + ": missing \"posers\" (a non-empty array such as [\"PT1\"] or [\"PF1(L)\", \"PF1(R)\", \"PT3\"])";
    }
    for (const json& p : *posers) {
      if (!p.is_string()) return where + ": posers must be strings";
      const auto gp = parse_graph_poser(p.get<std::string>());
      if (!gp) {
        return where + ": unknown poser " + in_quotes(p.get<std::string>()) +
               " (expected PF1-PF3, PT1-PT3 or PH1-PH4, feet optionally with (L) or (R))";
      }
      node.posers.push_back(*gp);
    }
    if (const auto params = n.find("params"); params != n.end()) {
      if (!params->is_object()) return where + ": \"params\" must be an object of numbers";
      for (const auto& [key, value] : params->items()) {
        if (!value.is_number() || !std::isfinite(value.get<double>())) {
          return where + ": params." + key + " must be a finite number";
        }
        node.params[key] = value.get<float>();
        // Each parameter must be one of the node's posers', within its range.
        std::optional<Error> why;
        for (const GraphPoser& gp : node.posers) {
          why = check_poser_params(gp.poser, {{key, node.params[key]}});
          if (!why) break;
        }
        if (why) return where + ": params: " + why->message;
      }
    }
    if (n.contains("doc") && n["doc"].is_string()) node.doc = n["doc"].get<std::string>();
    g.nodes.push_back(std::move(node));
  }

  std::string start;
  if (auto bad = get_string(doc, "start", f, &start)) return bad;
  g.start = g.find_node(start);
  if (g.start < 0) return f + ": start node " + in_quotes(start) + " is not among the nodes";

  // Edges.
  const auto edges = doc.find("edges");
  if (edges == doc.end() || !edges->is_array() || edges->empty()) {
    return f + ": missing \"edges\" (a non-empty array of {\"from\", \"to\", \"priority\", \"serves\"})";
  }
  for (size_t i = 0; i < edges->size(); ++i) {
    const json& e = (*edges)[i];
    const std::string where = f + ": edges[" + std::to_string(i) + "]";
    if (!e.is_object()) return where + ": must be an object";
    GraphEdge edge;
    std::string from, to;
    if (auto bad = get_string(e, "from", where, &from)) return bad;
    if (auto bad = get_string(e, "to", where, &to)) return bad;
    edge.from = g.find_node(from);
    edge.to = g.find_node(to);
    if (edge.from < 0) return where + ": unknown node " + in_quotes(from);
    if (edge.to < 0) return where + ": unknown node " + in_quotes(to);
    const auto priority = e.find("priority");
    if (priority == e.end() || !priority->is_number_integer()) return where + ": missing \"priority\" (an integer)";
    edge.priority = priority->get<int>();
    const auto serves = e.find("serves");
    if (serves == e.end() || !serves->is_array() || serves->empty()) {
      return where + ": missing \"serves\" (a non-empty array of [A_from, A_to] pairs, \"*\" for any)";
    }
    for (const json& c : *serves) {
      if (!c.is_array() || c.size() != 2 || !c[0].is_string() || !c[1].is_string()) {
        return where + ": every \"serves\" entry must be a pair [A_from, A_to] of strings";
      }
      GraphConfig cfg{c[0].get<std::string>(), c[1].get<std::string>()};
      for (const std::string* id : {&cfg.from, &cfg.to}) {
        if (*id != "*" && !g.find_action(*id)) return where + ": serves unknown action " + in_quotes(*id);
      }
      edge.serves.push_back(std::move(cfg));
    }
    g.edges.push_back(std::move(edge));
  }

  if (const auto jumps = doc.find("jumps"); jumps != doc.end()) {
    if (!jumps->is_object()) return f + ": \"jumps\" must map jump kinds to action ids";
    for (const auto& [kind, action] : jumps->items()) {
      if (!action.is_string() || !g.find_action(action.get<std::string>())) {
        return f + ": jumps." + kind + " must name a declared action";
      }
      g.jumps[kind] = action.get<std::string>();
    }
  }

  if (auto bad = check_traversals(g)) return bad;
  *out = std::move(g);
  return std::nullopt;
}
}  // namespace

std::optional<Error> load_action_graph(std::string_view json_text, std::string_view file_name,
                                             ActionGraph* out) {
  // Every access above checks the type first; this guard keeps a case it missed an error
  // (with the file's name) rather than an uncaught exception.
  try {
    return load_action_graph_unguarded(json_text, file_name, out);
  } catch (const nlohmann::json::exception& e) {
    return std::string(file_name) + ": " + e.what();
  }
}

namespace {

// A shipped graph that does not load is a build defect (tests/core/action_graph_tests.cc
// loads both), never a user's input: a failed check, not an Error.
ActionGraph load_shipped(std::string_view file) {
  const std::string_view text = embedded_file(file);
  MEIHUA_CHECK(!text.empty(), "data/" + std::string(file) + " is not embedded in the binary; every data/*.json is embedded when CMake configures: restore the file and rebuild");
  ActionGraph g;
  const std::optional<Error> err = load_action_graph(text, file, &g);
  MEIHUA_CHECK(!err, "data/" + std::string(file) + " does not load: " + message_of(err) + "; the file is embedded at build time: fix it and rebuild");
  return g;
}

}  // namespace

const ActionGraph& stance_graph() {
  static const ActionGraph g = load_shipped("stance_graph.json");
  return g;
}

const ActionGraph& hand_graph() {
  static const ActionGraph g = load_shipped("hand_graph.json");
  return g;
}

bool PlanJob::validate() const {
  auto fail = [&](const std::string& why) {
    if (error) *error = why;
    return false;
  };
  if (graph == nullptr || nodes == nullptr) return fail("plan: no graph or no output given");
  if (graph->start < 0) return fail(graph->file + ": graph not loaded");
  for (const std::string* id : {&from, &to}) {
    if (!graph->find_action(*id)) {
      std::string known;
      for (const GraphAction& a : graph->actions) known += (known.empty() ? "" : ", ") + a.id;
      return fail("unknown action " + in_quotes(*id) + " in " + graph->file + " (known: " + known + ")");
    }
  }
  return true;
}

bool PlanJob::run() const {
  if (!validate()) return false;
  nodes->clear();
  int node = graph->start;
  nodes->push_back(node);
  // A loaded graph always comes back (checked at load); the bound guards hand-made ones.
  for (size_t steps = 0; steps <= graph->nodes.size(); ++steps) {
    const int e = graph->next_edge(node, from, to);
    if (e < 0) break;
    node = graph->edges[static_cast<size_t>(e)].to;
    nodes->push_back(node);
    if (node == graph->start) return true;
  }
  if (error) *error = graph->file + ": (" + from + ", " + to + ") does not get back to the start node";
  return false;
}

std::optional<Error> plan_jump(const ActionGraph& graph, std::string_view kind, std::vector<int>* nodes) {
  const auto it = graph.jumps.find(std::string(kind));
  if (it == graph.jumps.end()) {
    std::string known;
    for (const auto& [k, a] : graph.jumps) known += (known.empty() ? "" : ", ") + k;
    return "unknown jump kind " + in_quotes(kind) + " in " + graph.file + " (known: " + known + ")";
  }
  Error err;
  PlanJob job{&graph, it->second, it->second, nodes, &err};
  if (!job.run()) return err;
  if (nodes->size() >= 2) {
    nodes->pop_back();
    nodes->erase(nodes->begin());
  }
  return std::nullopt;
}

std::string format_plan(const ActionGraph& graph, const std::vector<int>& nodes) {
  std::string s;
  for (int n : nodes) {
    const GraphNode& node = graph.nodes[static_cast<size_t>(n)];
    if (!s.empty()) s += ' ';
    if (node.posers.size() == 1) {
      s += format_graph_poser(node.posers[0]);
      continue;
    }
    s += '{';
    for (size_t i = 0; i < node.posers.size(); ++i) {
      if (i) s += ' ';
      s += format_graph_poser(node.posers[i]);
    }
    s += '}';
  }
  return s;
}

}  // namespace meihua
