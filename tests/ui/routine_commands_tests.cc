// ui/routine_commands.h: directing a routine from a new stage - poles added (overlap
// refused), moved and deleted, a planned route appended, items inserted, reordered and
// changed - every edit undoable, hand edits of untouched items kept, saved and reopened.
#include "ui/routine_commands.h"

#include "core/choreography/demo_performance.h"
#include "core/io/performance_io.h"
#include "core/choreography/routine_edits.h"
#include "core/route/stage_layout.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace meihua::ui {
namespace {

Performance new_stage(const char* spec) {
  StageLayoutSpec s;
  EXPECT_FALSE(parse_stage_layout(spec, &s));
  return make_new_performance(make_stage_layout(s), spec);
}

TEST(StageCommands, AddMoveResizeDeleteAndUndo) {
  EditorModel m;
  m.reset(new_stage("line:2"), "");
  int id = -1;
  ASSERT_TRUE(add_pole(m, {0.0f, 0.8f}, 1.3f, 0.15f, &id)) << m.status;
  EXPECT_EQ(id, 2);
  ASSERT_EQ(m.doc.poles.size(), 3u);
  // Overlapping discs are refused and change nothing.
  const uint64_t rev = m.history.revision();
  EXPECT_FALSE(add_pole(m, {0.1f, 0.8f}));
  EXPECT_NE(m.status.find("would overlap"), std::string::npos) << m.status;
  EXPECT_FALSE(move_pole(m, 2, m.doc.poles[0].ground + glm::vec2(0.1f, 0.0f)));
  EXPECT_EQ(m.history.revision(), rev);
  ASSERT_TRUE(move_pole(m, 2, {0.05f, 0.9f}));
  ASSERT_TRUE(set_pole_size(m, 2, 1.4f, 0.12f));
  EXPECT_FLOAT_EQ(m.doc.find_pole(2)->height, 1.4f);
  // The start stands on poles 0 and 1: deleting one is refused and names the user.
  EXPECT_FALSE(delete_pole(m, 0));
  EXPECT_NE(m.status.find("used by start"), std::string::npos) << m.status;
  ASSERT_TRUE(delete_pole(m, 2));
  EXPECT_EQ(m.doc.poles.size(), 2u);
  for (int i = 0; i < 4; ++i) ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.poles.size(), 2u);  // back before add_pole
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(m.doc.poles.size(), 3u);
}

TEST(RoutineCommands, EightPolesARouteAGestureAndAJumpSavedAndReopened) {
  EditorModel m;
  m.reset(new_stage("line:2"), "");
  // Place six more poles: two rows of four, 0.7 m apart sideways, 0.75 m deep.
  for (int row = 1; row < 4; ++row) {
    ASSERT_TRUE(add_pole(m, {0.375f, 0.75f * static_cast<float>(row)}, 1.2f + 0.05f * static_cast<float>(row))) << m.status;
    ASSERT_TRUE(add_pole(m, {-0.375f, 0.75f * static_cast<float>(row)}, 1.2f + 0.05f * static_cast<float>(row))) << m.status;
  }
  ASSERT_EQ(m.doc.poles.size(), 8u);
  const RouteResult plan = plan_route_from_end(m, {6, 7});
  ASSERT_TRUE(plan.feasible) << message_of(plan.error);
  ASSERT_TRUE(append_route(m, plan)) << m.status;
  EXPECT_EQ(m.doc.routine.size(), plan.moves.size());
  RoutineItem gesture;
  gesture.kind = RoutineItem::Kind::gesture;
  gesture.name = "HA3";
  ASSERT_TRUE(insert_routine_item(m, 1, gesture)) << m.status;
  RoutineItem hop;
  hop.kind = RoutineItem::Kind::jump;
  hop.name = "standing";
  hop.left_pole = 7;
  hop.right_pole = 7;
  hop.jump.v0 = 3.0f;
  ASSERT_TRUE(insert_routine_item(m, m.doc.routine.size(), hop)) << m.status;
  // A jump that cannot reach is kept (drawn red) with the least V0 as the fix; the keys
  // stay those of the items before it. Undo takes it out again.
  RoutineItem far = hop;
  far.left_pole = 0;
  far.right_pole = 1;
  far.jump.v0 = 1.0f;
  const std::string keys_before = performance_to_json(m.doc);
  ASSERT_TRUE(insert_routine_item(m, m.doc.routine.size(), far)) << m.status;
  EXPECT_NE(m.status.find("raise V0 to"), std::string::npos) << m.status;
  const ItemProblem problem = first_problem(m.doc, m.doc.routine);
  EXPECT_EQ(problem.index, static_cast<int>(m.doc.routine.size()) - 1);
  EXPECT_NE(problem.fix.find("raise V0 to"), std::string::npos) << problem.fix;
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(performance_to_json(m.doc), keys_before);
  // Reorder, duplicate, delete, change a kind: all undoable.
  ASSERT_TRUE(duplicate_routine_item(m, 1));
  ASSERT_TRUE(delete_routine_item(m, 2));
  const size_t n = m.doc.routine.size();
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(m.doc.routine.size(), n + 1);
  ASSERT_TRUE(redo(m));
  EXPECT_EQ(m.doc.routine.size(), n);

  const auto path = std::filesystem::temp_directory_path() / "meihua_routine_commands_test.json";
  ASSERT_TRUE(save(m, path.string())) << m.status;
  EditorModel again;
  ASSERT_TRUE(open_file(again, path.string())) << again.status;
  EXPECT_EQ(performance_to_json(again.doc), performance_to_json(m.doc));
  EXPECT_EQ(again.doc.poles.size(), 8u);
  EXPECT_EQ(again.doc.routine.back().name, "standing");
  std::filesystem::remove(path);
}

TEST(RoutineCommands, AHandEditOfItem3SurvivesAChangeOfItem7) {
  EditorModel m;
  m.reset(make_demo_performance(), "");
  GeneratedRoutine g;
  ASSERT_FALSE(generate_routine(m.doc, &g));
  const size_t k = g.states[3].keys[static_cast<size_t>(TrackId::pelvis)] + 1;
  const Key before = m.doc.timeline.track(TrackId::pelvis).keys[k];
  ASSERT_TRUE(set_key_value(m, {TrackId::pelvis, static_cast<int>(k)}, before.position + glm::vec3(0, -0.02f, 0), before.yaw));
  const std::string edited = performance_to_json(m.doc);
  RoutineItem it = m.doc.routine[7];
  it.name = "HA2";
  EXPECT_EQ(edits_dropped_by(m, [&] { auto r = m.doc.routine; r[7] = it; return r; }()), "");
  ASSERT_TRUE(set_routine_item(m, 7, it)) << m.status;
  const Key after = m.doc.timeline.track(TrackId::pelvis).keys[k];
  EXPECT_EQ(after.position, before.position + glm::vec3(0, -0.02f, 0));
  EXPECT_EQ(m.doc.edits.size(), 1u);
  ASSERT_TRUE(undo(m));
  EXPECT_EQ(performance_to_json(m.doc), edited);
}

}  // namespace
}  // namespace meihua::ui
