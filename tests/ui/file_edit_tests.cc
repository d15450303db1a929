// ui/commands.h files: open, save (atomic, makes clean), dirty flag, autosave and recovery.
#include "ui/commands.h"

#include "core/io/performance_io.h"
#include "ui_fixture.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <thread>

namespace meihua::ui {
namespace {

namespace fs = std::filesystem;
using test::scratch_dir;
using test::times;

std::string write_fixture(const std::string& dir) {
  const std::string path = dir + "/perf.json";
  EXPECT_FALSE(save_performance(test::make_test_performance(), path).has_value());
  return path;
}

TEST(Files, OpenReportsLocatedErrors) {
  const std::string dir = scratch_dir("open_errors");
  EditorModel m;
  EXPECT_FALSE(open_file(m, dir + "/missing.json"));
  EXPECT_NE(m.status.find("missing.json"), std::string::npos);
  { std::ofstream(dir + "/bad.json") << "{\n  \"format\": 3,\n"; }
  const Result r = open_file(m, dir + "/bad.json");
  EXPECT_FALSE(r);
  EXPECT_NE(r.error.find("bad.json:"), std::string::npos) << r.error;
}

TEST(Files, EditSaveReopen) {
  const std::string dir = scratch_dir("save_reopen");
  const std::string path = write_fixture(dir);
  EditorModel m;
  ASSERT_TRUE(open_file(m, path)) << m.status;
  EXPECT_FALSE(m.dirty());
  ASSERT_TRUE(set_key_time(m, {TrackId::pelvis, 1}, 0.6, false));
  EXPECT_TRUE(m.dirty());
  ASSERT_TRUE(save(m)) << m.status;
  EXPECT_FALSE(m.dirty());
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  // Undo after saving makes it dirty again; redo returns to the saved state.
  undo(m);
  EXPECT_TRUE(m.dirty());
  redo(m);
  EXPECT_FALSE(m.dirty());
  EditorModel again;
  ASSERT_TRUE(open_file(again, path));
  EXPECT_NEAR(times(again, TrackId::pelvis)[1], 0.6, 1e-9);
  EXPECT_EQ(again.doc.timeline.key_count(), m.doc.timeline.key_count());
}

TEST(Files, SaveNeedsAFileNameAndReportsFailures) {
  EditorModel m = test::make_test_model();
  EXPECT_FALSE(save(m));
  const std::string dir = scratch_dir("save_fail");
  EXPECT_FALSE(save(m, dir + "/no/such/folder/x.json"));
  EXPECT_NE(m.status.find("x.json"), std::string::npos);
  ASSERT_TRUE(save(m, dir + "/x.json"));
  EXPECT_EQ(m.path, dir + "/x.json");
}

TEST(Files, AutosaveAfterTheIntervalAndRecover) {
  const std::string dir = scratch_dir("autosave");
  const std::string path = write_fixture(dir);
  EditorModel m;
  ASSERT_TRUE(open_file(m, path));
  m.autosave_interval = 10.0;
  EXPECT_FALSE(autosave_tick(m, 100.0));  // clean: nothing to do
  ASSERT_TRUE(set_key_time(m, {TrackId::pelvis, 1}, 0.6, false));
  EXPECT_FALSE(autosave_tick(m, 100.0));  // the interval starts with the first edit
  EXPECT_FALSE(autosave_tick(m, 105.0));
  EXPECT_TRUE(autosave_tick(m, 110.0));
  EXPECT_TRUE(fs::exists(m.autosave_path()));
  EXPECT_FALSE(autosave_tick(m, 130.0));  // nothing new since
  // The editor "crashes"; the next session finds the autosave.
  EditorModel next;
  ASSERT_TRUE(open_file(next, path));
  EXPECT_EQ(pending_autosave(next), path + ".autosave");
  ASSERT_TRUE(recover_autosave(next));
  EXPECT_TRUE(next.dirty());
  EXPECT_NEAR(times(next, TrackId::pelvis)[1], 0.6, 1e-9);
  undo(next);  // back to the file on disk
  EXPECT_DOUBLE_EQ(times(next, TrackId::pelvis)[1], 0.5);
  redo(next);
  ASSERT_TRUE(save(next));
  EXPECT_FALSE(fs::exists(path + ".autosave"));  // saving removes it
  EXPECT_EQ(pending_autosave(next), "");
  EXPECT_FALSE(recover_autosave(next));
}

TEST(Files, DiscardRemovesTheAutosave) {
  const std::string dir = scratch_dir("discard");
  const std::string path = write_fixture(dir);
  EditorModel m;
  ASSERT_TRUE(open_file(m, path));
  ASSERT_FALSE(save_performance(m.doc, m.autosave_path()).has_value());
  EXPECT_FALSE(pending_autosave(m).empty());
  discard_autosave(m);
  EXPECT_EQ(pending_autosave(m), "");
}

TEST(Files, DemoWithoutAFileNeverAutosaves) {
  EditorModel m = test::make_test_model();
  ASSERT_TRUE(set_key_time(m, {TrackId::pelvis, 1}, 0.6, false));
  EXPECT_EQ(m.autosave_path(), "");
  EXPECT_FALSE(autosave_tick(m, 0.0));
  EXPECT_FALSE(autosave_tick(m, 1e6));
}

}  // namespace
}  // namespace meihua::ui
