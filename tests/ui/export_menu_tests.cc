// File > Export: the document is written next to its file, and the status bar says so.
#include "core/choreography/demo_performance.h"
#include "ui/export_menu.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace meihua::ui {
namespace {

TEST(ExportMenu, WritesNextToTheDocument) {
  const std::filesystem::path dir = std::filesystem::path(MEIHUA_BINARY_DIR) / "test-scratch" / "export_menu";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Performance perf = make_demo_performance();
  EditorModel m;
  m.reset(perf, (dir / "routine.json").string());
  EXPECT_EQ(export_path(m, ExportKind::gltf), (dir / "routine.glb").string());
  ASSERT_TRUE(export_document(m, ExportKind::bvh)) << m.status;
  EXPECT_TRUE(std::filesystem::exists(dir / "routine.bvh"));
  EXPECT_NE(m.status.find("exported"), std::string::npos) << m.status;
  ASSERT_TRUE(export_document(m, ExportKind::gltf)) << m.status;
  EXPECT_GT(std::filesystem::file_size(dir / "routine.glb"), 100000u);
}

TEST(ExportMenu, RefusesAnUnreachableJumpAndReportsBadFolders) {
  EditorModel m;
  Performance perf = make_demo_performance();
  for (RoutineItem& item : perf.routine) {
    if (item.kind == RoutineItem::Kind::jump) {
      item.jump.v0 = 0.5f;
      break;
    }
  }
  m.reset(perf, "/nonexistent-folder/routine.json");
  EXPECT_FALSE(export_document(m, ExportKind::gltf));
  EXPECT_NE(m.status.find("out of reach at v0 0.50"), std::string::npos) << m.status;
  m.reset(make_demo_performance(), "/nonexistent-folder/routine.json");
  EXPECT_FALSE(export_document(m, ExportKind::bvh));
  EXPECT_NE(m.status.find("export failed: "), std::string::npos) << m.status;
}

}  // namespace
}  // namespace meihua::ui
