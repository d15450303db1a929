// Every file of the core fuzz corpora tests/fuzz/corpus/<harness>/ (the seeds, and each
// input that ever crashed a harness, added there) run through that harness's checks in
// the ordinary test build: what once failed stays a test. One parameterised test over
// the harnesses; each harness file defines LLVMFuzzerTestOneInput, renamed here so both
// live in one binary.
#define LLVMFuzzerTestOneInput fuzz_performance_one_input
#include "fuzz/fuzz_performance.cc"
#undef LLVMFuzzerTestOneInput
#define LLVMFuzzerTestOneInput fuzz_action_graph_one_input
#include "fuzz/fuzz_action_graph.cc"
#undef LLVMFuzzerTestOneInput

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace {

struct Harness {
  const char* corpus;  // folder under tests/fuzz/corpus
  int (*one_input)(const uint8_t*, size_t);
};

void PrintTo(const Harness& h, std::ostream* os) { *os << h.corpus; }

class FuzzCorpus : public ::testing::TestWithParam<Harness> {};

TEST_P(FuzzCorpus, EveryFileKeepsTheHarnessPromises) {
  const Harness& h = GetParam();
  const std::filesystem::path dir = std::filesystem::path(MEIHUA_SOURCE_DIR) / "tests/fuzz/corpus" / h.corpus;
  size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string bytes = ss.str();
    SCOPED_TRACE(entry.path().string());
    // The harness aborts on a broken promise; a sanitizer build stops on any report.
    EXPECT_EQ(h.one_input(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()), 0);
    ++files;
  }
  EXPECT_GT(files, 1u) << "no corpus in " << dir;
}

INSTANTIATE_TEST_SUITE_P(Harnesses, FuzzCorpus,
                         ::testing::Values(Harness{"performance", fuzz_performance_one_input},
                                           Harness{"action_graph", fuzz_action_graph_one_input}),
                         [](const ::testing::TestParamInfo<Harness>& p) { return std::string(p.param.corpus); });

}  // namespace
