#include "core/choreography/action_graph.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace meihua {
namespace {

std::string plan(const ActionGraph& g, const std::string& from, const std::string& to) {
  std::vector<int> nodes;
  Error err;
  PlanJob job{&g, from, to, &nodes, &err};
  if (!job.run()) return "error: " + err.message;
  return format_plan(g, nodes);
}

// A small valid graph: A1 goes PT1 -> PT2 -> PT1, A2 goes PT1 -> PT2 -> PF2 -> PT1.
std::string small_graph(const std::string& nodes_extra = "", const std::string& edges_extra = "",
                        const std::string& start = "PT1") {
  return R"({"format": "meihua-action-graph", "version": 1, "graph": "stance", "start": ")" + start + R"(",
    "actions": [{"id": "A1", "name": "one"}, {"id": "A2", "name": "two"}],
    "nodes": [{"id": "PT1", "posers": ["PT1"]}, {"id": "PT2", "posers": ["PT2"]},
              {"id": "PF2", "posers": ["PF2"]})" + nodes_extra + R"(],
    "edges": [{"from": "PT1", "to": "PT2", "priority": 1, "serves": [["*", "*"]]},
              {"from": "PT2", "to": "PT1", "priority": 1, "serves": [["*", "*"]]},
              {"from": "PT2", "to": "PF2", "priority": 2, "serves": [["*", "A2"]]},
              {"from": "PF2", "to": "PT1", "priority": 1, "serves": [["*", "*"]]})" + edges_extra + R"(]})";
}

std::string load_error(const std::string& text) {
  ActionGraph g;
  auto err = load_action_graph(text, "test_graph.json", &g);
  return err ? err->message : std::string();
}

TEST(ActionGraph, SmallGraphLoadsAndPlansByPriority) {
  ActionGraph g;
  ASSERT_EQ(load_action_graph(small_graph(), "test_graph.json", &g), std::nullopt);
  EXPECT_EQ(plan(g, "A1", "A1"), "PT1 PT2 PT1");
  EXPECT_EQ(plan(g, "A1", "A2"), "PT1 PT2 PF2 PT1");
  EXPECT_EQ(plan(g, "A2", "A2"), "PT1 PT2 PF2 PT1");
}

TEST(ActionGraph, RejectsMalformedJson) {
  const std::string err = load_error("{\"format\": ");
  EXPECT_NE(err.find("test_graph.json: malformed JSON"), std::string::npos) << err;
  EXPECT_NE(load_error("[1, 2]").find("must be a JSON object"), std::string::npos);
}

// Found by the fuzzer: a number no double holds made nlohmann-json throw out_of_range,
// which escaped as an uncaught exception (abort) instead of an error.
TEST(ActionGraph, ANumberTooLargeForADoubleIsAnErrorNotAnAbort) {
  const std::string err = load_error("\n 4444.444e444e\"4\"4");
  EXPECT_NE(err.find("test_graph.json: malformed JSON"), std::string::npos) << err;
  EXPECT_NE(load_error("{\"format\": 1e999}").find("malformed JSON"), std::string::npos);
}

TEST(ActionGraph, RejectsWrongFormatAndMissingFields) {
  std::string text = small_graph();
  text.replace(text.find("meihua-action-graph"), 19, "something-else");
  EXPECT_NE(load_error(text).find("format is \"something-else\""), std::string::npos);
  text = small_graph();
  text.replace(text.find("\"priority\": 2"), 13, "\"priority\": \"high\"");
  EXPECT_NE(load_error(text).find("edges[2]: missing \"priority\""), std::string::npos) << load_error(text);
}

TEST(ActionGraph, RejectsUnknownPoser) {
  const std::string err = load_error(small_graph(R"(, {"id": "X", "posers": ["PX9"]})"));
  EXPECT_NE(err.find("test_graph.json: node \"X\": unknown poser \"PX9\""), std::string::npos) << err;
  EXPECT_NE(load_error(small_graph(", {\"id\": \"X\", \"posers\": [\"PF1(Q)\"]}")).find("unknown poser \"PF1(Q)\""),
            std::string::npos);
}

TEST(ActionGraph, RejectsBadNodeParams) {
  std::string err = load_error(small_graph(R"(, {"id": "X", "posers": ["PF2"], "params": {"lfit": 0.3}})"));
  EXPECT_NE(err.find("test_graph.json: node \"X\": params: PF2: unknown parameter \"lfit\""), std::string::npos) << err;
  err = load_error(small_graph(R"(, {"id": "X", "posers": ["PF2"], "params": {"lift": 5}})"));
  EXPECT_NE(err.find("out of range"), std::string::npos) << err;
  err = load_error(small_graph(R"(, {"id": "X", "posers": ["PF2"], "params": {"lift": "high"}})"));
  EXPECT_NE(err.find("params.lift must be a finite number"), std::string::npos) << err;
  // A parameter of any of the node's posers is fine.
  ActionGraph g;
  EXPECT_EQ(load_action_graph(small_graph(R"j(, {"id": "X", "posers": ["PF1(L)", "PT3"], "params": {"lean": 0.2}})j"),
                              "test_graph.json", &g),
            std::nullopt);
}

TEST(ActionGraph, RejectsUnknownNodeAndAction) {
  std::string err = load_error(small_graph("", R"(, {"from": "PF2", "to": "PT9", "priority": 1, "serves": [["*", "*"]]})"));
  EXPECT_NE(err.find("edges[4]: unknown node \"PT9\""), std::string::npos) << err;
  err = load_error(small_graph("", R"(, {"from": "PF2", "to": "PT2", "priority": 5, "serves": [["A9", "*"]]})"));
  EXPECT_NE(err.find("edges[4]: serves unknown action \"A9\""), std::string::npos) << err;
  err = load_error(small_graph("", "", "NOPE"));
  EXPECT_NE(err.find("start node \"NOPE\""), std::string::npos) << err;
  err = load_error(small_graph(R"(, {"id": "PT2", "posers": ["PT2"]})"));
  EXPECT_NE(err.find("node \"PT2\": duplicate node id"), std::string::npos) << err;
}

TEST(ActionGraph, RejectsUnbreakableTie) {
  // A second edge out of PT2 serving (*, A2) with the same priority 2 as PT2 -> PF2.
  const std::string err = load_error(small_graph(R"(, {"id": "PT3", "posers": ["PT3"]})",
      R"(, {"from": "PT2", "to": "PT3", "priority": 2, "serves": [["A1", "A2"]]},
           {"from": "PT3", "to": "PT1", "priority": 1, "serves": [["*", "*"]]})"));
  EXPECT_NE(err.find("test_graph.json: node \"PT2\""), std::string::npos) << err;
  EXPECT_NE(err.find("edges[2] (PT2 -> PF2) and edges[4] (PT2 -> PT3) both serve (A1, A2) with priority 2"),
            std::string::npos) << err;
  EXPECT_NE(err.find("unbreakable tie"), std::string::npos);
}

TEST(ActionGraph, RejectsDeadEndAndLoop) {
  // PF2's only way out now serves A1 alone, so (A1, A2) ends at PF2.
  std::string text = small_graph();
  const size_t last = text.rfind("[[\"*\", \"*\"]]");
  text.replace(last, 12, "[[\"A1\", \"*\"]]");
  std::string err = load_error(text);
  EXPECT_NE(err.find("node \"PF2\" has no out-edge serving (A2, A2): the traversal cannot get back to PT1"),
            std::string::npos) << err;
  // A higher-priority edge PF2 -> PF3 -> PF2 cycles forever for (*, A2).
  err = load_error(small_graph(R"(, {"id": "PF3", "posers": ["PF3"]})",
      R"(, {"from": "PF2", "to": "PF3", "priority": 3, "serves": [["*", "A2"]]},
           {"from": "PF3", "to": "PF2", "priority": 1, "serves": [["*", "*"]]})"));
  EXPECT_NE(err.find("loops through node \"PF2\""), std::string::npos) << err;
  EXPECT_NE(err.find("never gets back to PT1"), std::string::npos) << err;
}

TEST(ActionGraph, PoserTokens) {
  EXPECT_EQ(format_graph_poser(*parse_graph_poser("PF1(L)")), "PF1(L)");
  EXPECT_EQ(format_graph_poser(*parse_graph_poser("PT3")), "PT3");
  EXPECT_FALSE(parse_graph_poser("manual"));
  EXPECT_FALSE(parse_graph_poser("PF1("));
  EXPECT_FALSE(parse_graph_poser(""));
}

TEST(StanceGraph, ShippedGraphReproducesTheSeed) {
  const ActionGraph& g = stance_graph();
  EXPECT_EQ(g.nodes[static_cast<size_t>(g.start)].id, "PT1");
  EXPECT_EQ(plan(g, "AS4", "AS4"), "PT1 PT2 PF2 PT3 PF1 PF3 PF1 PT1");
  std::vector<int> nodes;
  ASSERT_EQ(plan_jump(g, "standing", &nodes), std::nullopt);
  EXPECT_EQ(format_plan(g, nodes), "PT2 {PF1(L) PF1(R) PT3} {PF1(L) PF1(R) PT3} {PF1(L) PF1(R) PT3} PT3");
  EXPECT_NE(plan_jump(g, "somersault", &nodes)->message.find("unknown jump kind \"somersault\""), std::string::npos);
}

TEST(StanceGraph, EveryActionStartsAndEndsAtPT1) {
  const ActionGraph& g = stance_graph();
  for (const GraphAction& a : g.actions) {
    for (const GraphAction& b : g.actions) {
      std::vector<int> nodes;
      PlanJob job{&g, a.id, b.id, &nodes, nullptr};
      ASSERT_TRUE(job.run()) << a.id << " " << b.id;
      EXPECT_EQ(nodes.front(), g.start);
      EXPECT_EQ(nodes.back(), g.start);
    }
  }
  // The first triangle step has no pivot; a continued one has (the configuration matters).
  EXPECT_EQ(plan(g, "AS1", "AS4"), "PT1 PT2 PF2 PT3 PF1 PF3 PT1");
  EXPECT_EQ(plan(g, "AS1", "AS1"), "PT1 PT2 PT1");
  EXPECT_EQ(plan(g, "AS4", "AS3"), "PT1 PT2 PF2 PF3 PT3 PT1");
}

TEST(StanceGraph, PlanValidation) {
  const ActionGraph& g = stance_graph();
  std::vector<int> nodes;
  Error err;
  EXPECT_FALSE((PlanJob{nullptr, "AS1", "AS1", &nodes, &err}.run()));
  EXPECT_FALSE((PlanJob{&g, "AS1", "AS1", nullptr, &err}.run()));
  EXPECT_FALSE((PlanJob{&g, "AS1", "AS99", &nodes, &err}.run()));
  EXPECT_NE(err.message.find("unknown action \"AS99\""), std::string::npos) << err.message;
}

TEST(HandGraph, ShippedGraphPlansGestures) {
  const ActionGraph& g = hand_graph();
  EXPECT_EQ(g.kind, "hand");
  EXPECT_EQ(plan(g, "HA1", "HA3"), "PH2 PH3 PH3 PH2");
  EXPECT_EQ(plan(g, "HA1", "HA2"), "PH2 PH1 PH2");
  EXPECT_EQ(plan(g, "HA2", "HA4"), "PH2 PH4 PH2");
  EXPECT_EQ(plan(g, "HA1", "HA5"), "PH2 PH2 PH1 PH2");
  EXPECT_EQ(plan(g, "HA1", "HA1"), "PH2 PH2");
}

}  // namespace
}  // namespace meihua
