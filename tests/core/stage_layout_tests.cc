// core/route/stage_layout.h: every layout keeps the rules of a real stage, a new performance
// stands on the first two poles and round-trips through the file, bad specs are refused.
#include "core/route/stage_layout.h"

#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/anim/sampler.h"

#include <gtest/gtest.h>

namespace meihua {
namespace {

StageLayoutSpec parse(std::string_view text) {
  StageLayoutSpec s;
  auto err = parse_stage_layout(text, &s);
  EXPECT_FALSE(err) << err->message;
  return s;
}

TEST(StageLayout, ParsesEveryForm) {
  EXPECT_EQ(parse("competition").kind, StageLayoutSpec::Kind::competition);
  EXPECT_EQ(parse("line:5").count, 5);
  const StageLayoutSpec g = parse("grid:3x4");
  EXPECT_EQ(g.rows, 3);
  EXPECT_EQ(g.cols, 4);
  EXPECT_EQ(parse("random:200").count, 200);
}

TEST(StageLayout, RefusesAbsurdSpecs) {
  StageLayoutSpec s;
  for (const char* bad : {"line:1", "line:0", "line:-3", "line:x", "line:", "random:100001", "random:99999999999",
                          "grid:0x5", "grid:3", "grid:5x1", "grid:200x200", "grid:2x", "hexagon", "competition:3", ""}) {
    const auto err = parse_stage_layout(bad, &s);
    ASSERT_TRUE(err) << bad;
    EXPECT_NE(err->message.find("layout "), std::string::npos) << err->message;
  }
}

TEST(StageLayout, CompetitionIsTheDemoStage) {
  const auto poles = make_stage_layout(parse("competition"));
  const auto demo = make_demo_routine().poles;
  ASSERT_EQ(poles.size(), 21u);
  for (size_t i = 0; i < poles.size(); ++i) {
    EXPECT_EQ(poles[i].id, demo[i].id);
    EXPECT_EQ(poles[i].ground, demo[i].ground);
    EXPECT_EQ(poles[i].height, demo[i].height);
  }
  const Performance p = make_new_performance(poles, "c");
  EXPECT_EQ(p.start_left_pole, 1);  // as the demo starts
  EXPECT_EQ(p.start_right_pole, 0);
}

TEST(StageLayout, EveryLayoutKeepsTheRules) {
  for (const char* spec : {"competition", "line:2", "line:9", "grid:2x2", "grid:4x6", "random:2", "random:3",
                           "random:8", "random:50", "random:200", "random:1000"}) {
    for (uint32_t seed : {1u, 2u, 77u}) {
      StageLayoutSpec s = parse(spec);
      s.seed = seed;
      const auto poles = make_stage_layout(s);
      const auto broken = check_stage_rules(poles);
      EXPECT_FALSE(broken) << spec << " seed " << seed << ": " << broken->message;
      for (size_t i = 0; i < poles.size(); ++i) EXPECT_EQ(poles[i].id, static_cast<int>(i)) << spec;
    }
  }
  EXPECT_EQ(make_stage_layout(parse("grid:3x5")).size(), 15u);
  EXPECT_EQ(make_stage_layout(parse("random:37")).size(), 37u);
}

TEST(StageLayout, RandomDependsOnTheSeedOnly) {
  StageLayoutSpec a = parse("random:30"), b = a;
  b.seed = 2;
  const auto pa = make_stage_layout(a), pa2 = make_stage_layout(a), pb = make_stage_layout(b);
  ASSERT_EQ(pa.size(), pa2.size());
  bool differs = false;
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].ground, pa2[i].ground);
    EXPECT_EQ(pa[i].height, pa2[i].height);
    differs = differs || pa[i].ground != pb[i].ground || pa[i].height != pb[i].height;
  }
  EXPECT_TRUE(differs);
  // Heights really vary over the allowed range on a big stage.
  float lo = 9, hi = 0;
  for (const Pole& p : make_stage_layout(parse("random:400"))) lo = std::min(lo, p.height), hi = std::max(hi, p.height);
  EXPECT_LT(lo, 1.5f);
  EXPECT_GT(hi, 1.8f);
}

TEST(StageLayout, RulesNameTheBrokenPoles) {
  std::vector<Pole> poles = make_stage_layout(parse("line:3"));
  poles[2].ground = poles[1].ground + glm::vec2(0.2f, 0.0f);
  auto err = check_stage_rules(poles);
  ASSERT_TRUE(err);
  EXPECT_NE(err->message.find("poles 1 and 2: top discs overlap"), std::string::npos) << err->message;
  poles = make_stage_layout(parse("line:3"));
  poles[1].height = 3.0f;
  err = check_stage_rules(poles);
  ASSERT_TRUE(err);
  EXPECT_NE(err->message.find("pole 1: top at 3.00 m"), std::string::npos) << err->message;
  poles = make_stage_layout(parse("line:3"));
  poles[2].ground.x -= 3.0f;
  err = check_stage_rules(poles);
  ASSERT_TRUE(err);
  EXPECT_NE(err->message.find("pole 2: no neighbour"), std::string::npos) << err->message;
}

TEST(StageLayout, NewPerformanceStandsOnTheFirstTwoPolesAndRoundTrips) {
  for (const char* spec : {"competition", "line:4", "grid:3x3", "random:20"}) {
    const Performance p = make_new_performance(make_stage_layout(parse(spec)), spec);
    EXPECT_TRUE(p.routine.empty());
    EXPECT_GT(p.timeline.key_count(), 0u) << spec;
    EXPECT_TRUE(check_performance(p).empty()) << spec;
    const std::string text = performance_to_json(p);
    const PerformanceLoadResult r = parse_performance(text, spec);
    ASSERT_TRUE(r.ok()) << (r.errors.empty() ? "" : r.errors[0].to_string());
    EXPECT_EQ(performance_to_json(*r.performance), text);
    // Sampled: both feet planted on the start poles.
    const Skeleton sk;
    PoseSample s;
    SamplePoseJob job{&p, &sk, 0.0, true, &s};
    ASSERT_TRUE(job.run());
    EXPECT_EQ(s.planted[0], p.start_left_pole) << spec;
    EXPECT_EQ(s.planted[1], p.start_right_pole) << spec;
    for (const IkResult& ik : s.ik) EXPECT_LT(ik.shortfall, 1e-3f) << spec;
  }
}

}  // namespace
}  // namespace meihua
