// core/choreography/routine_edits.h: a routine change keeps the hand edits of the items it does not
// touch (before it: the same bytes; after it: the same offset from the new keys), says
// which it drops, and the edits round-trip through the file with located errors.
#include "core/choreography/routine_edits.h"

#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"

#include <gtest/gtest.h>

#include <sstream>

namespace meihua {
namespace {

// The saved line of key `k` of `track` (the file writes one key per line).
std::string key_line(const Performance& p, TrackId track, size_t k) {
  const std::string text = performance_to_json(p);
  std::string head = "\"";
  head += track_name(track);
  head += "\": [";
  size_t at = text.find(head);
  EXPECT_NE(at, std::string::npos);
  at = text.find('\n', at) + 1;
  for (size_t i = 0; i < k; ++i) at = text.find('\n', at) + 1;
  return text.substr(at, text.find('\n', at) - at);
}

size_t first_key_of(const GeneratedRoutine& g, TrackId t, int item) {
  return g.states[static_cast<size_t>(item)].keys[static_cast<size_t>(t)];
}

TEST(RoutineEdits, ChangingItem7KeepsTheEditOfItem3ToTheByte) {
  Performance doc = make_demo_performance();
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(doc, &g));
  // Hand edits: a pelvis key of item 3 and one of item 20.
  const size_t k3 = first_key_of(g, TrackId::pelvis, 3) + 1;
  const size_t k20 = first_key_of(g, TrackId::pelvis, 20) + 1;
  ASSERT_LT(k3, first_key_of(g, TrackId::pelvis, 4));
  auto& pelvis = doc.timeline.track(TrackId::pelvis).keys;
  pelvis[k3].position += glm::vec3(0.013f, -0.021f, 0.007f);
  pelvis[k3].ease = Ease::handles(0.3f, 0.6f);
  pelvis[k20].position.y -= 0.03f;
  const std::string before = key_line(doc, TrackId::pelvis, k3);
  const glm::vec3 pos20 = pelvis[k20].position;

  // Change item 7 (a gesture) and item 6 is untouched too.
  std::vector<RoutineItem> routine = doc.routine;
  ASSERT_EQ(routine[7].kind, RoutineItem::Kind::gesture);
  routine[7].name = "HA2";
  RoutineChange plan = plan_routine_change(doc, g, routine);
  EXPECT_EQ(plan.first, 7u);
  EXPECT_TRUE(plan.dropped.empty());
  ASSERT_EQ(plan.kept.size(), 1u);  // item 3's edit is before the change: kept as it is
  EXPECT_EQ(plan.kept[0].item, 20);

  RoutineChange report;
  ASSERT_FALSE(change_routine(doc, g, routine, &report));
  EXPECT_EQ(doc.routine[7].name, "HA2");
  EXPECT_EQ(key_line(doc, TrackId::pelvis, k3), before);
  // Item 20's key is its regenerated key moved by the same offset (the gesture does not
  // move the body, so here that is the very same place).
  const size_t n20 = first_key_of(g, TrackId::pelvis, 20) + 1;
  EXPECT_NEAR(doc.timeline.track(TrackId::pelvis).keys[n20].position.y, pos20.y, 1e-5f);
  EXPECT_NEAR(doc.timeline.track(TrackId::pelvis).keys[n20].position.y,
              g.keys.track(TrackId::pelvis).keys[n20].position.y - 0.03f, 1e-5f);
  // The document records both edits, and they survive save and load.
  ASSERT_EQ(doc.edits.size(), 2u);
  const std::string text = performance_to_json(doc);
  EXPECT_NE(text.find("\"edits\": [\n    {\"track\": \"pelvis\", \"item\": 3, \"key\": 1, \"offset\": ["),
            std::string::npos);
  const PerformanceLoadResult r = parse_performance(text, "edited.json");
  ASSERT_TRUE(r.ok()) << r.errors[0].to_string();
  ASSERT_EQ(r.performance->edits.size(), 2u);
  EXPECT_EQ(performance_to_json(*r.performance), text);
}

// A routine change regenerates at the document's tempo (item lengths are in beats): the
// keys are those of generating the changed routine from scratch, at 80 BPM, not at the
// default tempo; and an item with a length in beats keeps it.
TEST(RoutineEdits, AChangeRegeneratesAtTheDocumentsTempo) {
  Performance doc = make_demo_performance();
  TempoSettings slow;
  slow.bpm = 80.0;
  doc.tempo = TempoMap(slow);
  doc.routine[9].beats = 3.0;
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(doc, &g));
  doc.timeline = g.keys;
  std::vector<RoutineItem> routine = doc.routine;
  routine[7].params["swing"] = 0.2f;
  if (routine[7].kind != RoutineItem::Kind::gesture) routine[7].params = {{"depth", 0.12f}};
  ASSERT_FALSE(change_routine(doc, g, routine));

  Performance fresh = doc;  // the whole document generated anew, tempo and all
  ASSERT_FALSE(generate_timeline(fresh));
  const Timeline& want = fresh.timeline;
  EXPECT_NEAR(doc.timeline.duration(), want.duration(), 1e-9);
  EXPECT_GT(doc.timeline.duration(), 0.0);
  for (size_t t = 0; t < doc.timeline.tracks.size(); ++t) {
    const auto& got = doc.timeline.tracks[t].keys;
    const auto& exp = want.tracks[t].keys;
    ASSERT_EQ(got.size(), exp.size()) << "track " << t;
    for (size_t k = 0; k < got.size(); ++k) EXPECT_NEAR(got[k].time, exp[k].time, 1e-9) << "track " << t << " key " << k;
  }
  // Item 9 lasts its 3 beats at 80 BPM: 2.25 s.
  ASSERT_GT(fresh.reports.size(), 9u);
  EXPECT_NEAR(fresh.reports[9].end - fresh.reports[9].start, 2.25, 1e-6);
}

TEST(RoutineEdits, AChangedItemDropsItsEditsAndSaysSo) {
  Performance doc = make_demo_performance();
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(doc, &g));
  const size_t k = first_key_of(g, TrackId::right_foot, 5);
  ASSERT_LT(k, first_key_of(g, TrackId::right_foot, 6));
  doc.timeline.track(TrackId::right_foot).keys[k + 1].yaw += 0.1f;
  std::vector<RoutineItem> routine = doc.routine;
  routine[5].params["lift"] = 0.4f;
  const RoutineChange plan = plan_routine_change(doc, g, routine);
  EXPECT_EQ(plan.first, 5u);
  ASSERT_EQ(plan.dropped.size(), 1u);
  ASSERT_EQ(plan.dropped_text.size(), 1u);
  EXPECT_NE(plan.dropped_text[0].find("right_foot key "), std::string::npos) << plan.dropped_text[0];
  EXPECT_NE(plan.dropped_text[0].find("of routine[5] (action AS2)"), std::string::npos) << plan.dropped_text[0];
  ASSERT_FALSE(change_routine(doc, g, routine));
  EXPECT_TRUE(doc.edits.empty());
  // What is left is exactly what the new routine generates.
  Performance fresh = doc;
  ASSERT_FALSE(generate_timeline(fresh));
  EXPECT_EQ(performance_to_json(fresh), performance_to_json(doc));
}

TEST(RoutineEdits, InsertingAnItemShiftsTheLaterEdits) {
  Performance doc = make_demo_performance();
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(doc, &g));
  const size_t k = first_key_of(g, TrackId::left_hand, 25);
  doc.timeline.track(TrackId::left_hand).keys[k].position.x += 0.02f;
  std::vector<RoutineItem> routine = doc.routine;
  RoutineItem wave;
  wave.kind = RoutineItem::Kind::gesture;
  wave.name = "HA4";
  routine.insert(routine.begin() + 10, wave);
  const RoutineChange plan = plan_routine_change(doc, g, routine);
  ASSERT_EQ(plan.kept.size(), 1u);
  EXPECT_EQ(plan.kept[0].item, 26);
  ASSERT_FALSE(change_routine(doc, g, routine));
  ASSERT_EQ(doc.edits.size(), 1u);
  EXPECT_EQ(doc.edits[0].item, 26);
  EXPECT_NEAR(doc.edits[0].offset.x, 0.02f, 1e-6f);
}

TEST(RoutineEdits, BadEditsAreLocated) {
  Performance doc = make_demo_performance();
  std::string text = performance_to_json(doc);
  const std::string bad =
      ",\n  \"edits\": [\n    {\"track\": \"pelvis\", \"item\": 999, \"key\": 0},\n    {\"track\": \"tail\", \"item\": 1, "
      "\"key\": -2, \"wobble\": 1},\n    {\"track\": \"pelvis\", \"item\": 1, \"key\": 0, \"ease\": [2, 0, 1, 1], "
      "\"interp\": \"bouncy\"}\n  ]\n}\n";
  text = text.substr(0, text.rfind("\n}\n")) + bad;
  const PerformanceLoadResult r = parse_performance(text, "bad.json");
  ASSERT_FALSE(r.ok());
  std::string all;
  for (const auto& e : r.errors) all += e.to_string() + "\n";
  EXPECT_NE(all.find(": /edits/0/item: item 999 is outside the routine"), std::string::npos) << all;
  EXPECT_NE(all.find(": /edits/1/track: expected \"track\""), std::string::npos) << all;
  EXPECT_NE(all.find(": /edits/1/key: key must be 0 to 1000000"), std::string::npos) << all;
  EXPECT_NE(all.find(": /edits/1/wobble: unknown field"), std::string::npos) << all;
  EXPECT_NE(all.find(": /edits/2/ease: x1 and x2 must be in [0, 1]"), std::string::npos) << all;
  EXPECT_NE(all.find(": /edits/2/interp: expected"), std::string::npos) << all;
  EXPECT_NE(all.find("bad.json:"), std::string::npos) << all;
  EXPECT_EQ(all.find("bad.json:0:0"), std::string::npos) << all;  // every one has a line
}

TEST(RoutineEdits, FilesWithoutEditsKeepTheirBytes) {
  const Performance doc = make_demo_performance();
  const std::string text = performance_to_json(doc);
  EXPECT_EQ(text.find("\"edits\""), std::string::npos);
  EXPECT_TRUE(text.ends_with("  ]\n}\n"));
}

}  // namespace
}  // namespace meihua
