// The core's error type: where in the document (a JSON pointer) and what.
#include "core/choreography/choreography.h"
#include "core/choreography/demo_performance.h"
#include "core/error.h"

#include <gtest/gtest.h>

namespace meihua {
namespace {

TEST(Error, RoutineIndexComesFromThePointer) {
  EXPECT_EQ(Error("/routine/4", "x").routine_index(), 4);
  EXPECT_EQ(Error("/routine/12/v0", "x").routine_index(), 12);
  EXPECT_EQ(Error("/routine/0/params/lift", "x").routine_index(), 0);
  EXPECT_EQ(Error("x").routine_index(), -1);
  EXPECT_EQ(Error("/poles/3", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routine", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routine/", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routine/4x", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routine/-1", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routines/4", "x").routine_index(), -1);
  EXPECT_EQ(Error("/routine/99999999999999999999", "x").routine_index(), -1);  // out of int range
}

TEST(Error, RoutineErrorAndToString) {
  const Error at = routine_error(7, "routine[7] (jump standing): too far");
  EXPECT_EQ(at.pointer, "/routine/7");
  EXPECT_EQ(at.routine_index(), 7);
  EXPECT_EQ(at.to_string(), "/routine/7: routine[7] (jump standing): too far");
  const Error whole = routine_error(-1, "fps must be > 0");
  EXPECT_EQ(whole.pointer, "");
  EXPECT_EQ(whole.to_string(), "fps must be > 0");
}

// The choreographer's errors point at the item at fault, so the editor can select it.
TEST(Error, ChoreographyErrorsPointAtTheItem) {
  Performance p = make_demo_routine();
  ASSERT_GE(p.routine.size(), 3u);
  p.routine[2].left_pole = 999;  // not on the stage
  const auto err = generate_timeline(p);
  ASSERT_TRUE(err.has_value());
  EXPECT_EQ(err->routine_index(), 2) << err->to_string();
  EXPECT_EQ(err->pointer, "/routine/2");
  EXPECT_EQ(err->message.rfind("routine[2]", 0), 0u) << err->message;

  Performance no_fps = make_demo_routine();
  no_fps.fps = 0.0;
  const auto bad = generate_timeline(no_fps);
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->pointer, "");
  EXPECT_EQ(bad->routine_index(), -1);
}

}  // namespace
}  // namespace meihua
