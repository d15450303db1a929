// ui/direct_state.h: directing from an empty stage as the window does it - poles added
// one by one, a route planned by picking the goal pole and accepted as one undoable
// edit, target poles picked by clicking, a gesture and a jump added by hand; an item
// that cannot be generated is kept (red) with its reason and fix, the items before it
// keep their keys, and fixing it brings the rest back.
#include "ui/direct_state.h"

#include "ui/commands.h"

#include "core/choreography/choreography.h"
#include "core/io/performance_io.h"
#include "core/choreography/routine_edits.h"

#include <gtest/gtest.h>

namespace meihua::ui {
namespace {

// The window test's stage: eight poles 0.8 m apart along +X, alternately 0.25 m off the line.
constexpr float kX0 = -2.8f, kDx = 0.8f;
glm::vec2 place(int i) { return {kX0 + kDx * static_cast<float>(i), i % 2 ? 0.25f : 0.0f}; }

void eight_poles(EditorModel& m) {
  Performance empty;
  empty.name = "new stage";
  m.reset(empty, "");
  for (int i = 0; i < 8; ++i) {
    int id = -1;
    ASSERT_TRUE(add_pole(m, place(i), 1.5f, 0.15f, &id)) << m.status;
    ASSERT_EQ(id, i);
  }
  ASSERT_EQ(m.doc.start_left_pole, 0);
  ASSERT_EQ(m.doc.start_right_pole, 0);
}

TEST(StageMode, RouteFromTheFirstPoleToTheLast) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  ASSERT_TRUE(start_pole_pick(m, s, PolePick::route_goal));
  ASSERT_TRUE(pick_pole_click(m, s, 7));  // left foot
  EXPECT_EQ(s.pick, PolePick::route_goal);
  EXPECT_TRUE(s.has_plan) << m.status;    // the one-pole goal on show meanwhile
  const Result r = pick_pole_click(m, s, 7);  // right foot: both on pole 7
  ASSERT_TRUE(r) << m.status;
  EXPECT_EQ(s.pick, PolePick::none);
  ASSERT_TRUE(s.plan.feasible) << message_of(s.plan.error);
  ASSERT_FALSE(s.plan.moves.empty());
  EXPECT_GE(s.plan_path.size(), 2u);
  EXPECT_NEAR(s.plan_path.back().x, place(7).x, 1e-4f);
  const uint64_t rev = m.history.revision();
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  EXPECT_FALSE(s.has_plan);
  EXPECT_TRUE(s.plan_path.empty());
  EXPECT_EQ(m.history.revision(), rev + 1);  // one edit
  const size_t n = m.doc.routine.size();
  ASSERT_GT(n, 0u);
  EXPECT_EQ(s.item_first, 0);
  EXPECT_EQ(s.item_last, static_cast<int>(n) - 1);
  EXPECT_EQ(first_problem(m.doc, m.doc.routine).index, -1);
  // Where it ends: both feet on pole 7.
  EXPECT_EQ(route_start_at(m, n).left, 7);
  EXPECT_EQ(route_start_at(m, n).right, 7);

  // A gesture and a jump by hand; the jump's target poles picked by clicking pole 6.
  RoutineItem g;
  g.kind = RoutineItem::Kind::gesture;
  g.name = "HA2";
  ASSERT_TRUE(insert_routine_item(m, n, g)) << m.status;
  const size_t route_jumps = m.doc.timeline.jumps.size();
  RoutineItem j;
  j.kind = RoutineItem::Kind::jump;
  j.name = "standing";
  ASSERT_TRUE(insert_routine_item(m, n + 1, j)) << m.status;
  s.select_item(static_cast<int>(n) + 1, false);
  ASSERT_TRUE(start_pole_pick(m, s, PolePick::item_poles));
  ASSERT_TRUE(pick_pole_click(m, s, 6));
  ASSERT_TRUE(pick_pole_click(m, s, 6)) << m.status;
  EXPECT_EQ(m.doc.routine[n + 1].left_pole, 6);
  EXPECT_EQ(m.doc.routine[n + 1].right_pole, 6);
  EXPECT_EQ(first_problem(m.doc, m.doc.routine).index, -1) << first_problem(m.doc, m.doc.routine).reason;
  EXPECT_EQ(m.doc.timeline.jumps.size(), route_jumps + 1);
  // A gesture has no target poles to pick.
  s.select_item(static_cast<int>(n), false);
  EXPECT_FALSE(start_pole_pick(m, s, PolePick::item_poles));

  // Saved and read back: the same stage and routine, and it validates.
  const std::string text = performance_to_json(m.doc);
  const PerformanceLoadResult back = parse_performance(text, "directed.json");
  ASSERT_TRUE(back.ok()) << (back.errors.empty() ? "" : back.errors.front().message);
  EXPECT_EQ(back.performance->poles.size(), 8u);
  EXPECT_EQ(back.performance->routine.size(), n + 2);
}

TEST(StageMode, ReplaceTheSelectedItemsWithAPlan) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {4, 4};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  const size_t n = m.doc.routine.size();
  ASSERT_GE(n, 2u);
  // Replace everything after the first item with a plan to pole 7 from where it stands.
  s.select_item(1, false);
  s.select_item(static_cast<int>(n) - 1, true);
  s.plan_replace = true;
  s.goal = {7, 7};
  plan_to_goal(m, s);
  ASSERT_TRUE(s.plan.feasible) << message_of(s.plan.error);
  EXPECT_EQ(s.plan_first, 1u);
  EXPECT_EQ(s.plan_end, n);
  const RoutineItem first = m.doc.routine[0];
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  EXPECT_EQ(m.doc.routine[0].name, first.name);
  EXPECT_EQ(route_start_at(m, m.doc.routine.size()).left, 7);
  // One undo brings the old routine back.
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.routine.size(), n);
}

TEST(StageMode, AnInfeasibleItemIsKeptWithItsFix) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {3, 3};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  const size_t n = m.doc.routine.size();
  const Timeline before = m.doc.timeline;
  const size_t route_jumps = before.jumps.size();
  // A step to pole 7, 2.4 m away: beyond the leg's reach. Kept, not refused.
  RoutineItem far;
  far.name = "AS2";
  far.left_pole = 7;
  far.right_pole = 3;
  RoutineItem after;
  after.kind = RoutineItem::Kind::gesture;
  after.name = "HA3";
  ASSERT_TRUE(insert_routine_item(m, n, far)) << m.status;
  ASSERT_TRUE(insert_routine_item(m, n + 1, after)) << m.status;
  ASSERT_EQ(m.doc.routine.size(), n + 2);
  const ItemProblem p = first_problem(m.doc, m.doc.routine);
  EXPECT_EQ(p.index, static_cast<int>(n));
  EXPECT_FALSE(p.reason.empty());
  EXPECT_NE(p.fix.find("reach"), std::string::npos) << p.reason << " / " << p.fix;
  EXPECT_NE(m.status.find("routine[" + std::to_string(n) + "]"), std::string::npos) << m.status;
  // The keys are the feasible prefix's, unchanged.
  for (size_t t = 0; t < before.tracks.size(); ++t) EXPECT_EQ(m.doc.timeline.tracks[t].keys.size(), before.tracks[t].keys.size());
  // A jump its V0 cannot make: the fix names the least V0.
  RoutineItem jump;
  jump.kind = RoutineItem::Kind::jump;
  jump.name = "pole";
  jump.left_pole = jump.right_pole = 7;
  jump.jump.v0 = 2.0f;
  ASSERT_TRUE(set_routine_item(m, n, jump)) << m.status;
  const ItemProblem pj = first_problem(m.doc, m.doc.routine);
  EXPECT_EQ(pj.index, static_cast<int>(n));
  EXPECT_NE(pj.fix.find("raise V0 to"), std::string::npos) << pj.reason << " / " << pj.fix;
  // Fixed: the rest generates again (the gesture after it too).
  jump.jump.v0 = 6.0f;
  ASSERT_TRUE(set_routine_item(m, n, jump)) << m.status;
  EXPECT_EQ(first_problem(m.doc, m.doc.routine).index, -1) << first_problem(m.doc, m.doc.routine).reason;
  EXPECT_EQ(m.doc.timeline.jumps.size(), route_jumps + 1);
}

TEST(StageMode, ADeletedPoleLeavesItsItemsRed) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {3, 3};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  // Pole 2 may or may not be stood on; pole 3 is the goal.
  EXPECT_NE(pole_users(m.doc, 3), "");
  EXPECT_FALSE(delete_pole(m, 3));  // asks: names the users
  EXPECT_NE(m.status.find("used by"), std::string::npos);
  ASSERT_TRUE(delete_pole_keep_items(m, 3)) << m.status;
  EXPECT_EQ(m.doc.find_pole(3), nullptr);
  const ItemProblem p = first_problem(m.doc, m.doc.routine);
  ASSERT_GE(p.index, 0);
  EXPECT_NE(p.fix.find("no longer exists"), std::string::npos) << p.reason << " / " << p.fix;
  // Undo brings the pole and the keys back.
  ASSERT_TRUE(undo(m));
  EXPECT_NE(m.doc.find_pole(3), nullptr);
  EXPECT_EQ(first_problem(m.doc, m.doc.routine).index, -1);
  // The start's pole cannot go.
  EXPECT_FALSE(delete_pole_keep_items(m, 0));
}

TEST(StageMode, MovingAPoleRegeneratesWhatStandsOnIt) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {2, 2};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  const glm::vec3 foot_before = m.doc.timeline.track(TrackId::left_foot).keys.back().position;
  ASSERT_TRUE(move_pole(m, 2, place(2) + glm::vec2(0.0f, 0.1f))) << m.status;
  const glm::vec3 foot_after = m.doc.timeline.track(TrackId::left_foot).keys.back().position;
  EXPECT_NEAR(foot_after.z - foot_before.z, 0.1f, 0.02f);
  // Far away: the items on it cannot be generated; kept red, then moved back.
  ASSERT_TRUE(move_pole(m, 2, {5.0f, 5.0f})) << m.status;
  EXPECT_GE(first_problem(m.doc, m.doc.routine).index, 0);
  ASSERT_TRUE(move_pole(m, 2, place(2))) << m.status;
  EXPECT_EQ(first_problem(m.doc, m.doc.routine).index, -1);
}

// The commands reuse the generation the previous one left; after undo, redo and a new
// document (whose revisions start again) every result is still the routine's own keys.
TEST(StageMode, ReusedGenerationsMatchAFreshOne) {
  auto fresh_keys = [](const Performance& doc) {
    Performance copy = doc;
    EXPECT_FALSE(generate_timeline(copy));
    return performance_to_json(copy);
  };
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {5, 5};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  RoutineItem g;
  g.kind = RoutineItem::Kind::gesture;
  g.name = "HA4";
  ASSERT_TRUE(insert_routine_item(m, 1, g));
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  ASSERT_TRUE(undo(m));
  g.name = "HA3";
  ASSERT_TRUE(insert_routine_item(m, 0, g));
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  ASSERT_TRUE(move_pole(m, 5, place(5) + glm::vec2(0.05f, 0.0f), 77));
  ASSERT_TRUE(move_pole(m, 5, place(5) + glm::vec2(0.1f, 0.0f), 77));  // one drag, merged
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  ASSERT_TRUE(undo(m));
  ASSERT_TRUE(redo(m));
  ASSERT_TRUE(delete_routine_item(m, 0));
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  // Another document, the same revision numbers.
  eight_poles(m);
  s.goal = {2, 2};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  EXPECT_EQ(performance_to_json(m.doc), fresh_keys(m.doc));
  EXPECT_EQ(current_problem(m).index, -1);
}

// Before a change the panel says which hand edits it would drop: those of the items it
// changes, none of the others - also right after another change (the reused generation).
TEST(StageMode, SaysWhichHandEditsAChangeDrops) {
  EditorModel m;
  eight_poles(m);
  DirectState s;
  s.goal = {7, 7};
  plan_to_goal(m, s);
  ASSERT_TRUE(accept_plan(m, s)) << m.status;
  ASSERT_GE(m.doc.routine.size(), 2u);
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(m.doc, &g));
  const size_t k = g.states[1].keys[static_cast<size_t>(TrackId::pelvis)];  // item 1's first pelvis key
  const Key before = m.doc.timeline.track(TrackId::pelvis).keys[k];
  ASSERT_TRUE(set_key_value(m, {TrackId::pelvis, static_cast<int>(k)}, before.position + glm::vec3(0, -0.02f, 0), before.yaw));
  RoutineItem gesture;
  gesture.kind = RoutineItem::Kind::gesture;
  gesture.name = "HA2";
  ASSERT_TRUE(insert_routine_item(m, m.doc.routine.size(), gesture)) << m.status;
  auto changed = [&](size_t i) {
    auto r = m.doc.routine;
    r[i].params["depth"] = 0.11f;
    return r;
  };
  EXPECT_NE(edits_dropped_by(m, changed(1)).find("pelvis"), std::string::npos) << edits_dropped_by(m, changed(1));
  EXPECT_EQ(edits_dropped_by(m, changed(m.doc.routine.size() - 1)), "");
  // The panel lists them with the item before any change.
  const auto of1 = hand_edits_of_item(m, 1);
  ASSERT_EQ(of1.size(), 1u);
  EXPECT_NE(of1[0].find("routine[1]"), std::string::npos) << of1[0];
  EXPECT_TRUE(hand_edits_of_item(m, 0).empty());
  EXPECT_TRUE(hand_edits_of_item(m, 99).empty());
}

}  // namespace
}  // namespace meihua::ui
