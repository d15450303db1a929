// The performance file's "tempo" and "audio" fields: round trips, canonical bytes, and
// every bad value reported at its line:col.
#include "core/io/performance_io.h"
#include "core/io/tempo_io.h"

#include <gtest/gtest.h>

#include <string>

namespace meihua {
namespace {

const char* kHead = "{\n  \"format\": \"meihua-performance\",\n  \"version\": 1,\n";

Performance with_tempo() {
  Performance p;
  p.name = "drum";
  TempoSettings s;
  s.bpm = 126.5;
  s.first_beat = 0.41;
  s.beats_per_bar = 3;
  s.changes = {{32.0, 132.0}, {64.5, 120.25}};
  p.tempo = TempoMap(s);
  p.audio = "audio/drum \"take 2\".flac";
  return p;
}

std::vector<std::string> error_lines(const PerformanceLoadResult& r) {
  std::vector<std::string> out;
  for (const PerformanceError& e : r.errors) out.push_back(e.to_string());
  return out;
}

TEST(TempoIo, RoundTripsAndIsByteStable) {
  const Performance p = with_tempo();
  const std::string text = performance_to_json(p);
  EXPECT_NE(text.find("  \"tempo\": {\"bpm\": 126.5, \"first_beat\": 0.41, \"beats_per_bar\": 3, \"changes\": "
                      "[{\"beat\": 32, \"bpm\": 132}, {\"beat\": 64.5, \"bpm\": 120.25}]},\n"
                      "  \"audio\": \"audio/drum \\\"take 2\\\".flac\",\n  \"poles\""),
            std::string::npos)
      << text;
  const PerformanceLoadResult r = parse_performance(text, "drum.json");
  ASSERT_TRUE(r.ok()) << error_lines(r).front();
  ASSERT_TRUE(r.performance->tempo);
  EXPECT_EQ(*r.performance->tempo, *p.tempo);
  EXPECT_EQ(r.performance->audio, p.audio);
  EXPECT_EQ(performance_to_json(*r.performance), text);
  EXPECT_TRUE(check_performance(p).empty());
}

TEST(TempoIo, AbsentFieldsAreNotWrittenAndDefaultsApply) {
  Performance p;
  const std::string text = performance_to_json(p);
  EXPECT_EQ(text.find("tempo"), std::string::npos);
  EXPECT_EQ(text.find("audio"), std::string::npos);
  const PerformanceLoadResult r = parse_performance(std::string(kHead) + "  \"tempo\": {\"bpm\": 90}\n}\n");
  ASSERT_TRUE(r.ok()) << error_lines(r).front();
  ASSERT_TRUE(r.performance->tempo);
  EXPECT_EQ(r.performance->tempo->settings().bpm, 90.0);
  EXPECT_EQ(r.performance->tempo->settings().first_beat, 0.0);
  EXPECT_EQ(r.performance->tempo->settings().beats_per_bar, 4);
  EXPECT_TRUE(r.performance->tempo->settings().changes.empty());
  EXPECT_TRUE(r.performance->audio.empty());
}

TEST(TempoIo, TypeErrorsAreLocated) {
  const std::string text = std::string(kHead) +
      "  \"tempo\": {\"bpm\": \"fast\", \"first_beat\": null, \"beats_per_bar\": 2.5,\n"
      "            \"changes\": [{\"beat\": 4}, 7, {\"beat\": 8, \"bpm\": 100, \"ramp\": true}], \"swing\": 0.1},\n"
      "  \"audio\": 7\n}\n";
  const auto lines = error_lines(parse_performance(text, "t.json"));
  const std::vector<std::string> expected = {
      "t.json:4:20: /tempo/bpm: expected a number, got string",
      "t.json:4:42: /tempo/first_beat: expected a number, got null",
      "t.json:4:65: /tempo/beats_per_bar: expected an integer, got a fractional number",
      "t.json:5:25: /tempo/changes/0: missing field \"bpm\"",
      "t.json:5:38: /tempo/changes/1: expected a tempo change {\"beat\": B, \"bpm\": X}, got number",
      "t.json:5:73: /tempo/changes/2/ramp: unknown field \"ramp\" (known: beat, bpm)",
      "t.json:5:90: /tempo/swing: unknown field \"swing\" (known: bpm, first_beat, beats_per_bar, changes)",
      "t.json:6:12: /audio: expected the audio file's path (a string), got number",
  };
  EXPECT_EQ(lines, expected);
}

TEST(TempoIo, BadValuesAreLocated) {
  auto first_error = [](const std::string& tempo) {
    const auto r = parse_performance(std::string(kHead) + "  \"tempo\": " + tempo + "\n}\n", "v.json");
    return r.errors.empty() ? std::string("no error") : r.errors.front().to_string();
  };
  EXPECT_EQ(first_error("{\"bpm\": 0}"), "v.json:4:20: /tempo/bpm: BPM must lie in [20, 400], got 0");
  EXPECT_EQ(first_error("{\"bpm\": 1e999}"), "v.json:4:20: /tempo/bpm: number 1e999 is not finite (too large for a double)");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"beats_per_bar\": 0}"),
            "v.json:4:42: /tempo/beats_per_bar: beats per bar must lie in [1, 32], got 0");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"beats_per_bar\": 99999999999}"),
            "v.json:4:42: /tempo/beats_per_bar: beats per bar must lie in [1, 32]");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"first_beat\": -1e9}"),
            "v.json:4:39: /tempo/first_beat: first beat time must lie within +-86400 s, got -1e+09");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"changes\": [{\"beat\": 8, \"bpm\": 90}, {\"beat\": 8, \"bpm\": 100}]}"),
            "v.json:4:70: /tempo/changes/1/beat: tempo changes must be at increasing beats (8 after 8)");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"changes\": [{\"beat\": -2, \"bpm\": 90}]}"),
            "v.json:4:46: /tempo/changes/0/beat: a tempo change must be at a beat in (0, 1e+06], got -2");
  EXPECT_EQ(first_error("{\"bpm\": 120, \"changes\": [{\"beat\": 2, \"bpm\": 900}]}"),
            "v.json:4:56: /tempo/changes/0/bpm: BPM must lie in [20, 400], got 900");
  EXPECT_EQ(first_error("[120]"), "v.json:4:12: /tempo: expected the tempo map (a JSON object), got array");
  EXPECT_EQ(first_error("{}"), "v.json:4:12: /tempo: missing field \"bpm\"");
  const auto r = parse_performance(std::string(kHead) + "  \"audio\": \"\"\n}\n", "a.json");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(), "a.json:4:12: /audio: empty audio path (omit \"audio\" for none)");
  const auto c = parse_performance(std::string(kHead) + "  \"audio\": \"a\\u0001b.wav\"\n}\n", "c.json");
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_EQ(c.errors[0].to_string(), "c.json:4:12: /audio: the audio path holds a control character");
}

TEST(TempoIo, ErrorsSortWithTheRestOfTheFile) {
  // A tempo error before a pole error in the file comes first in the list.
  const std::string text = std::string(kHead) + "  \"tempo\": {\"bpm\": -1},\n"
      "  \"poles\": [{\"id\": 0, \"x\": 0, \"z\": 0, \"height\": -1, \"radius\": 0.1}]\n}\n";
  const auto lines = error_lines(parse_performance(text, "s.json"));
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("s.json:4:", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1].rfind("s.json:5:", 0), 0u) << lines[1];
}

TEST(TempoIo, AudioPathsResolveAgainstThePerformanceFolder) {
  EXPECT_EQ(resolve_audio_path("/shows/a/perf.json", "drum.flac"), "/shows/a/drum.flac");
  EXPECT_EQ(resolve_audio_path("/shows/a/perf.json", "../audio/drum.flac"), "/shows/a/../audio/drum.flac");
  EXPECT_EQ(resolve_audio_path("/shows/a/perf.json", "/music/drum.ogg"), "/music/drum.ogg");
  EXPECT_EQ(resolve_audio_path("perf.json", "drum.wav"), "drum.wav");
  EXPECT_EQ(resolve_audio_path("perf.json", ""), "");
}

}  // namespace
}  // namespace meihua
