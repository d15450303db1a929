// Every file of the fuzz corpus tests/fuzz/corpus/action_graph/ (the seeds, and each input
// that ever crashed a harness, added there) run through the fuzz harness's checks in
// the ordinary test build: what once failed stays a test.
#include "fuzz/fuzz_action_graph.cc"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

TEST(FuzzCorpus, action_graph) {
  const std::filesystem::path dir = std::filesystem::path(MEIHUA_SOURCE_DIR) / "tests/fuzz/corpus/action_graph";
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    SCOPED_TRACE(entry.path().string());
    // The harness aborts on a broken promise; a sanitizer build stops on any report.
    EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
    ++files;
  }
  EXPECT_GT(files, 1u) << "no corpus in " << dir;
}

}  // namespace
