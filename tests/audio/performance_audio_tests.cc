// The drum a performance names: found next to the performance file, and a missing or
// broken one is a located error while the performance itself still loads.
#include "audio/performance_audio.h"
#include "audio/synth.h"
#include "core/io/performance_io.h"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>

namespace meihua::audio {
namespace {

class PerformanceAudioTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::string(MEIHUA_BINARY_DIR) + "/tests/perf_audio_" + std::to_string(::getpid());
    ::mkdir(dir_.c_str(), 0755);
    ::mkdir((dir_ + "/music").c_str(), 0755);
  }
  void TearDown() override {
    for (const char* f : {"/music/drum.flac", "/music/broken.wav", "/perf.json"}) ::unlink((dir_ + f).c_str());
    ::rmdir((dir_ + "/music").c_str());
    ::rmdir(dir_.c_str());
  }
  std::string write_performance(const std::string& audio) {
    const std::string path = dir_ + "/perf.json";
    std::ofstream(path) << "{\n  \"format\": \"meihua-performance\",\n  \"version\": 1,\n"
                        << "  \"tempo\": {\"bpm\": 100, \"first_beat\": 0.41},\n"
                        << "  \"audio\": \"" << audio << "\"\n}\n";
    return path;
  }
  std::string dir_;
};

TEST_F(PerformanceAudioTest, DecodesTheAudioBesideThePerformance) {
  const SynthTrack t = drum_pattern(100.0, 0.41, 3.0);
  ASSERT_FALSE(write_audio_file(dir_ + "/music/drum.flac", t.samples, t.sample_rate, AudioFileFormat::flac_pcm16));
  const std::string perf_path = write_performance("music/drum.flac");
  const PerformanceLoadResult r = load_performance(perf_path);
  ASSERT_TRUE(r.ok()) << r.errors.front().to_string();
  const PerformanceAudio a = load_performance_audio(*r.performance, perf_path);
  EXPECT_TRUE(a.named());
  ASSERT_TRUE(a.ok()) << (a.error ? a.error->to_string() : "");
  EXPECT_EQ(a.path, dir_ + "/music/drum.flac");
  EXPECT_EQ(a.audio->samples.size(), t.samples.size());
  EXPECT_FALSE(a.error.has_value());
}

TEST_F(PerformanceAudioTest, MissingAudioIsALocatedErrorAndThePerformanceStillLoads) {
  const std::string perf_path = write_performance("music/absent.ogg");
  const PerformanceLoadResult r = load_performance(perf_path);
  ASSERT_TRUE(r.ok()) << "the rest of the performance stays usable";
  EXPECT_EQ(r.performance->tempo->settings().bpm, 100.0);
  const PerformanceAudio a = load_performance_audio(*r.performance, perf_path);
  EXPECT_TRUE(a.named());
  EXPECT_FALSE(a.ok());
  ASSERT_TRUE(a.error.has_value());
  EXPECT_EQ(a.error->to_string(), perf_path + ":5:12: /audio: " + dir_ + "/music/absent.ogg: cannot open: No such file or directory");
}

TEST_F(PerformanceAudioTest, UndecodableAudioIsALocatedError) {
  std::ofstream(dir_ + "/music/broken.wav") << "RIFF....WAVEfmt garbage";
  const std::string perf_path = write_performance("music/broken.wav");
  const PerformanceLoadResult r = load_performance(perf_path);
  ASSERT_TRUE(r.ok());
  const PerformanceAudio a = load_performance_audio(*r.performance, perf_path);
  EXPECT_FALSE(a.ok());
  ASSERT_TRUE(a.error.has_value());
  EXPECT_EQ(a.error->to_string().rfind(perf_path + ":5:12: /audio: " + dir_ + "/music/broken.wav: not a WAV, FLAC or OGG file", 0), 0u)
      << a.error->to_string();
}

TEST_F(PerformanceAudioTest, NoAudioNamedIsNotAnError) {
  Performance p;
  const PerformanceAudio a = load_performance_audio(p, dir_ + "/perf.json");
  EXPECT_FALSE(a.named());
  EXPECT_FALSE(a.ok());
  EXPECT_FALSE(a.error.has_value());
}

}  // namespace
}  // namespace meihua::audio
