// Tests of the performance file: canonical round trip, located errors, hostile input,
// atomic save.
#include "core/io/performance_io.h"
#include "core/anim/transform.h"

#include <gtest/gtest.h>

#include <array>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

namespace meihua {
namespace {

namespace fs = std::filesystem;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

std::string data_path(const std::string& name) { return std::string(MEIHUA_TEST_DATA) + "/" + name; }

// A fresh, empty folder under the build tree for one test.
std::string scratch_dir(const std::string& name) {
  const fs::path dir = fs::path(MEIHUA_BINARY_DIR) / "test-scratch" / ("performance_io_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

const PerformanceError* find_error(const PerformanceLoadResult& r, const std::string& pointer) {
  for (const PerformanceError& e : r.errors) {
    if (e.pointer == pointer) return &e;
  }
  return nullptr;
}

std::string all_errors(const PerformanceLoadResult& r) {
  std::string s;
  for (const PerformanceError& e : r.errors) s += e.to_string() + "\n";
  return s;
}

// Expects an error at `pointer`, at line:col, whose message contains `what`.
void expect_error(const PerformanceLoadResult& r, const std::string& pointer, int line, int col, const std::string& what) {
  const PerformanceError* e = find_error(r, pointer);
  ASSERT_NE(e, nullptr) << "no error at " << pointer << "; got:\n" << all_errors(r);
  EXPECT_EQ(e->position.line, line) << e->to_string();
  EXPECT_EQ(e->position.col, col) << e->to_string();
  EXPECT_NE(e->message.find(what), std::string::npos) << e->to_string();
}

PerformanceLoadResult load_fixture(const std::string& name) { return load_performance(data_path(name)); }

// Bitwise equality of everything a file stores.
void expect_same(const Performance& a, const Performance& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.g, b.g);
  ASSERT_EQ(a.poles.size(), b.poles.size());
  for (size_t i = 0; i < a.poles.size(); ++i) {
    EXPECT_EQ(a.poles[i].id, b.poles[i].id);
    EXPECT_EQ(a.poles[i].ground, b.poles[i].ground);
    EXPECT_EQ(a.poles[i].height, b.poles[i].height);
    EXPECT_EQ(a.poles[i].radius, b.poles[i].radius);
  }
  EXPECT_EQ(a.start_left_pole, b.start_left_pole);
  EXPECT_EQ(a.start_right_pole, b.start_right_pole);
  EXPECT_EQ(a.start_yaw, b.start_yaw);
  ASSERT_EQ(a.routine.size(), b.routine.size());
  for (size_t i = 0; i < a.routine.size(); ++i) {
    const RoutineItem &x = a.routine[i], &y = b.routine[i];
    EXPECT_EQ(x.kind, y.kind);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.left_pole, y.left_pole);
    EXPECT_EQ(x.right_pole, y.right_pole);
    EXPECT_EQ(x.beats, y.beats);
    EXPECT_EQ(x.jump.v0, y.jump.v0);
    EXPECT_EQ(x.jump.high_arc, y.jump.high_arc);
    EXPECT_EQ(x.params, y.params);
  }
  for (int t = 0; t < kTrackCount; ++t) {
    const auto& ka = a.timeline.tracks[static_cast<size_t>(t)].keys;
    const auto& kb = b.timeline.tracks[static_cast<size_t>(t)].keys;
    ASSERT_EQ(ka.size(), kb.size()) << track_name(static_cast<TrackId>(t));
    for (size_t i = 0; i < ka.size(); ++i) {
      EXPECT_EQ(ka[i].time, kb[i].time);
      EXPECT_EQ(ka[i].poser, kb[i].poser);
      EXPECT_EQ(ka[i].position, kb[i].position);
      EXPECT_EQ(ka[i].yaw, kb[i].yaw);
      EXPECT_EQ(ka[i].interp, kb[i].interp);
      EXPECT_EQ(ka[i].ease.x1, kb[i].ease.x1);
      EXPECT_EQ(ka[i].ease.y1, kb[i].ease.y1);
      EXPECT_EQ(ka[i].ease.x2, kb[i].ease.x2);
      EXPECT_EQ(ka[i].ease.y2, kb[i].ease.y2);
      EXPECT_EQ(ka[i].pole, kb[i].pole);
      EXPECT_EQ(ka[i].group, kb[i].group);
      EXPECT_EQ(ka[i].params, kb[i].params);
    }
  }
  ASSERT_EQ(a.timeline.jumps.size(), b.timeline.jumps.size());
  for (size_t i = 0; i < a.timeline.jumps.size(); ++i) {
    const JumpSpan &x = a.timeline.jumps[i], &y = b.timeline.jumps[i];
    EXPECT_EQ(x.anticipate_start, y.anticipate_start);
    EXPECT_EQ(x.takeoff, y.takeoff);
    EXPECT_EQ(x.landing, y.landing);
    EXPECT_EQ(x.recover_end, y.recover_end);
    EXPECT_EQ(x.routine_index, y.routine_index);
    EXPECT_EQ(x.from_pole, y.from_pole);
    EXPECT_EQ(x.to_pole, y.to_pole);
  }
}

// A performance with awkward numbers everywhere (random floats, angles, tiny and huge).
Performance random_performance(uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::uniform_real_distribution<float> pos(0.01f, 3.0f);
  auto awkward = [&] {
    switch (rng() % 4) {
      case 0: return unit(rng) * 1e-7f;
      case 1: return unit(rng) * 1e6f;
      default: return unit(rng) * 3.0f;
    }
  };
  Performance p;
  p.name = "random \"quoted\" \\ name\twith tab " + std::to_string(seed);
  p.fps = 24.0 + rng() % 100 / 7.0;
  p.g = 9.0 + rng() % 1000 / 997.0;
  for (int i = 0; i < 5; ++i) {
    Pole pole;
    pole.id = i * 3 + 1;
    pole.ground = {awkward(), awkward()};
    pole.height = pos(rng);
    pole.radius = pos(rng) * 0.1f;
    p.poles.push_back(pole);
  }
  p.start_left_pole = 1;
  p.start_right_pole = 4;
  p.start_yaw = unit(rng) * 3.14159f;
  for (int i = 0; i < 4; ++i) {
    RoutineItem r;
    r.kind = static_cast<RoutineItem::Kind>(i % 3);
    // Names the graphs know, so the performance would generate.
    r.name = std::array<const char*, 4>{"AS1", "pole", "HA1", "AS4"}[static_cast<size_t>(i)];
    r.left_pole = (i % 2) ? 7 : -1;
    r.beats = (i % 2) ? 1.0 / 3.0 : 0.0;
    r.jump.v0 = pos(rng) + 1.0f;
    r.jump.high_arc = i == 1;
    if (i == 2) r.params = {{"lift", awkward()}, {"crouch", awkward()}};
    p.routine.push_back(r);
  }
  for (int t = 0; t < kTrackCount; ++t) {
    const TrackId id = static_cast<TrackId>(t);
    double time = 0.0;
    for (int i = 0; i < 6; ++i) {
      Key k;
      time += 1.0 / (1.0 + rng() % 97);
      k.time = time;
      k.poser = static_cast<Poser>(rng() % kPoserCount);
      k.position = is_swivel_track(id) ? glm::vec3(unit(rng) * 2.0f, 0.0f, 0.0f)
                                       : glm::vec3(awkward(), awkward(), awkward());
      k.yaw = (i % 2) ? unit(rng) * 3.14159f : 0.0f;
      k.interp = static_cast<Interp>(rng() % 3);
      if (i % 3 == 0) k.ease = Ease{pos(rng) / 3.0f, unit(rng), pos(rng) / 3.0f, unit(rng)};
      k.pole = (i % 2) ? 10 : -1;
      k.group = (i % 3) ? static_cast<int>(rng() % 5) : -1;
      if (i == 4) k.params = {{"step", awkward()}};
      // A foot that names a pole stands on its top (as the posers place it); so the
      // feet's flights stay short, every foot key is there.
      if (id == TrackId::left_foot || id == TrackId::right_foot) k.position = p.find_pole(10)->top();
      p.timeline.track(id).keys.push_back(k);
    }
    // A ballistic flight lands where a performer could: here, where it took off.
    auto& keys = p.timeline.track(id).keys;
    for (size_t i = 0; i + 1 < keys.size(); ++i) {
      if (keys[i].interp == Interp::ballistic) keys[i + 1].position = keys[i].position;
    }
  }
  p.timeline.jumps.push_back({0.25, 0.5, 1.0 / 3.0 + 0.5, 1.5, 1, 1, 13});
  return p;
}

// ---- round trip --------------------------------------------------------------------

// The fixture is a version-1 file: saved, it is version 2 with its one duration
// (1.5 s) in beats at the default 120 BPM, and otherwise the same bytes.
std::string as_version_2(std::string text) {
  text.replace(text.find("\"version\": 1"), 12, "\"version\": 2");
  const std::string duration = "\"duration\": 1.5";
  text.replace(text.find(duration), duration.size(), "\"beats\": 3");
  return text;
}

TEST(PerformanceIo, FixtureLoadsAndSavesByteIdentical) {
  const std::string text = read_text(data_path("perf_small.json"));
  const PerformanceLoadResult r = parse_performance(text, "perf_small.json");
  ASSERT_TRUE(r.ok()) << all_errors(r);
  const Performance& p = *r.performance;
  EXPECT_EQ(p.name, "three poles");
  ASSERT_EQ(p.poles.size(), 3u);
  EXPECT_EQ(p.poles[2].id, 7);
  EXPECT_FLOAT_EQ(p.poles[2].height, 1.6f);
  EXPECT_EQ(p.routine[1].kind, RoutineItem::Kind::jump);
  EXPECT_FLOAT_EQ(p.routine[1].jump.v0, 4.2f);
  const auto& pelvis = p.timeline.track(TrackId::pelvis).keys;
  ASSERT_EQ(pelvis.size(), 4u);
  EXPECT_EQ(pelvis[2].interp, Interp::ballistic);
  EXPECT_NEAR(pelvis[3].yaw, deg_to_rad(30.0f), 1e-6f);  // degrees in the file, radians in memory
  EXPECT_EQ(pelvis[1].group, 0);
  EXPECT_FLOAT_EQ(pelvis[1].params.at("crouch"), 0.15f);
  EXPECT_EQ(p.timeline.track(TrackId::left_foot).keys[2].pole, 7);
  EXPECT_FLOAT_EQ(p.timeline.track(TrackId::right_foot).keys[0].ease.x1, 0.25f);
  EXPECT_NEAR(p.timeline.track(TrackId::left_arm_swivel).keys[1].position.x, deg_to_rad(-10.5f), 1e-6f);
  ASSERT_EQ(p.timeline.jumps.size(), 1u);
  EXPECT_EQ(p.timeline.jumps[0].to_pole, 7);

  EXPECT_EQ(p.routine[1].beats, 3.0);
  EXPECT_EQ(performance_to_json(p), as_version_2(text));  // byte-stable but for the version's change
  const PerformanceLoadResult again = parse_performance(performance_to_json(p));
  ASSERT_TRUE(again.ok()) << all_errors(again);
  expect_same(p, *again.performance);
}

TEST(PerformanceIo, RandomPerformancesRoundTripExactly) {
  for (uint32_t seed = 1; seed <= 40; ++seed) {
    const Performance p = random_performance(seed);
    ASSERT_TRUE(check_performance(p).empty()) << check_performance(p).front().to_string();
    const std::string text = performance_to_json(p);
    const PerformanceLoadResult r = parse_performance(text);
    ASSERT_TRUE(r.ok()) << "seed " << seed << "\n" << all_errors(r);
    expect_same(p, *r.performance);
    EXPECT_EQ(performance_to_json(*r.performance), text) << "seed " << seed;
  }
}

TEST(PerformanceIo, HandWrittenDegreesStayAsWritten) {
  // A hand-written 37 degrees must save as 37, not 36.99999..., so the first save of a
  // hand-edited file does not churn every angle.
  const std::string text = read_text(data_path("perf_small.json"));
  std::string edited = text;
  const std::string from = "\"yaw_deg\": 30}";
  edited.replace(edited.find(from), from.size(), "\"yaw_deg\": 37}");
  const PerformanceLoadResult r = parse_performance(edited);
  ASSERT_TRUE(r.ok()) << all_errors(r);
  EXPECT_EQ(performance_to_json(*r.performance), as_version_2(edited));
}

TEST(PerformanceIo, FloatFormattingRoundTripsThroughDouble) {
  // The reader parses a decimal as a double and rounds it to float; every float's text
  // must survive that double rounding.
  std::mt19937 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const uint32_t bits = static_cast<uint32_t>(rng());
    float f;
    std::memcpy(&f, &bits, sizeof f);
    if (!std::isfinite(f)) continue;
    const std::string s = format_number(f);
    const float back = static_cast<float>(std::strtod(s.c_str(), nullptr));
    ASSERT_EQ(back, f == 0.0f ? 0.0f : f) << s;
  }
  EXPECT_EQ(format_number(0.1f), "0.1");
  EXPECT_EQ(format_number(-0.0f), "0");
  EXPECT_EQ(format_number(2.0), "2");
  EXPECT_EQ(format_number(std::nan("")), "0");
}

// ---- located errors ----------------------------------------------------------------

TEST(PerformanceIo, SyntaxErrorIsLocated) {
  const PerformanceLoadResult r = load_fixture("bad_syntax.json");
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  EXPECT_EQ(r.errors[0].position.line, 6);
  EXPECT_EQ(r.errors[0].position.col, 5);
  EXPECT_NE(r.errors[0].message.find("expected ',' or ']'"), std::string::npos) << r.errors[0].message;
  EXPECT_EQ(r.errors[0].to_string(), data_path("bad_syntax.json") + ":6:5: /poles: " + r.errors[0].message);
  EXPECT_FALSE(r.performance.has_value());
}

TEST(PerformanceIo, UnknownFormatAndVersion) {
  const PerformanceLoadResult f = load_fixture("bad_format.json");
  ASSERT_EQ(f.errors.size(), 1u) << all_errors(f);
  expect_error(f, "/format", 2, 13, "unknown format \"maya-scene\"");
  const PerformanceLoadResult v = load_fixture("bad_version.json");
  ASSERT_EQ(v.errors.size(), 1u) << all_errors(v);
  expect_error(v, "/version", 3, 14, "unsupported version 3 (this build reads versions 1 to 2)");
}

TEST(PerformanceIo, WrongTypes) {
  const PerformanceLoadResult r = load_fixture("bad_types.json");
  expect_error(r, "/name", 4, 11, "expected a string, got number");
  expect_error(r, "/fps", 5, 10, "expected a number, got string");
  expect_error(r, "/poles/0/id", 7, 12, "expected an integer");
  expect_error(r, "/tracks/pelvis/0/position", 11, 44, "expected [x, y, z]");
  EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);
  // Collected in file order.
  for (size_t i = 1; i < r.errors.size(); ++i) EXPECT_LT(r.errors[i - 1].position.line, r.errors[i].position.line);
}

TEST(PerformanceIo, UnknownNames) {
  const PerformanceLoadResult r = load_fixture("bad_names.json");
  expect_error(r, "/routine/0/kind", 5, 14, "unknown routine kind \"dance\"");
  expect_error(r, "/tracks/tail", 8, 13, "unknown track \"tail\"");
  expect_error(r, "/tracks/pelvis/0/poser", 10, 25, "unknown poser \"PX9\"");
  expect_error(r, "/tracks/pelvis/1/interp", 11, 65, "unknown interp \"cubic\"");
  EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);
}

TEST(PerformanceIo, MissingPoles) {
  const PerformanceLoadResult r = load_fixture("bad_missing_pole.json");
  expect_error(r, "/start/right_pole", 7, 43, "no pole with id 3");
  expect_error(r, "/routine/0/left_pole", 9, 52, "no pole with id 9");
  expect_error(r, "/tracks/left_foot/0/pole", 13, 65, "no pole with id 42");
  EXPECT_EQ(r.errors.size(), 3u) << all_errors(r);
}

TEST(PerformanceIo, TimeGoingBackwards) {
  const PerformanceLoadResult r = load_fixture("bad_time_backwards.json");
  expect_error(r, "/tracks/left_foot/3/t", 9, 13, "time goes backwards (2.5 after 3)");
  expect_error(r, "/tracks/left_foot/4/t", 10, 13, "two keys at time 2.5");
  EXPECT_EQ(r.errors.size(), 2u) << all_errors(r);
  EXPECT_EQ(r.errors[0].to_string(),
            data_path("bad_time_backwards.json") + ":9:13: /tracks/left_foot/3/t: time goes backwards (2.5 after 3)");
}

TEST(PerformanceIo, NonPositiveSizesAndRates) {
  const PerformanceLoadResult r = load_fixture("bad_values.json");
  expect_error(r, "/fps", 4, 10, "fps must be > 0");
  expect_error(r, "/g", 5, 8, "g must be > 0");
  expect_error(r, "/poles/0/height", 7, 41, "height must be > 0");
  expect_error(r, "/poles/1/radius", 8, 56, "radius must be > 0");
  EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);
}

TEST(PerformanceIo, NonFiniteNumber) {
  const PerformanceLoadResult r = load_fixture("bad_nonfinite.json");
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  expect_error(r, "/poles/0/x", 5, 20, "not finite");
}

TEST(PerformanceIo, DuplicatePoleIds) {
  const PerformanceLoadResult r = load_fixture("bad_duplicate_pole.json");
  ASSERT_EQ(r.errors.size(), 1u) << all_errors(r);
  expect_error(r, "/poles/2/id", 7, 12, "duplicate pole id 0 (first defined at /poles/0/id, line 5)");
}

TEST(PerformanceIo, UnknownAndMissingFieldsAndBadEase) {
  const PerformanceLoadResult r = load_fixture("bad_fields.json");
  expect_error(r, "/frames_per_second", 4, 24, "unknown field \"frames_per_second\"");
  expect_error(r, "/tracks/pelvis/0", 7, 7, "missing field \"position\"");
  expect_error(r, "/tracks/pelvis/1/ease", 8, 63, "must lie in [0, 1]");
  expect_error(r, "/tracks/pelvis/1/colour", 8, 91, "unknown field \"colour\"");
  EXPECT_EQ(r.errors.size(), 4u) << all_errors(r);
}

TEST(PerformanceIo, ManyErrorsAreCappedWithACount) {
  std::string text = "{\"format\": \"meihua-performance\", \"version\": 1, \"poles\": [\n";
  for (int i = 0; i < 50; ++i) {
    text += std::string(i ? ",\n" : "") + "{\"id\": " + std::to_string(i) + ", \"x\": 0, \"z\": 0, \"height\": -1, \"radius\": 0.1}";
  }
  text += "]}";
  const PerformanceLoadResult r = parse_performance(text, "many.json");
  ASSERT_EQ(r.errors.size(), kMaxReportedErrors + 1);
  EXPECT_EQ(r.errors.back().to_string(), "many.json: ... and 30 more errors");
  EXPECT_EQ(r.errors[0].position.line, 2);
}

TEST(PerformanceIo, MissingFileAndDirectory) {
  const PerformanceLoadResult r = load_performance("/nonexistent/perf.json");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].to_string(), "/nonexistent/perf.json: cannot open: No such file or directory");
  const PerformanceLoadResult d = load_performance(MEIHUA_TEST_DATA);
  ASSERT_EQ(d.errors.size(), 1u);
  EXPECT_NE(d.errors[0].message.find("directory"), std::string::npos);
}

// ---- hostile input -----------------------------------------------------------------

TEST(PerformanceIo, EveryTruncationFailsCleanly) {
  const std::string text = read_text(data_path("perf_small.json"));
  // The document closes at the last '}'; a prefix without it cannot be a whole document.
  const size_t complete = text.rfind('}') + 1;
  for (size_t n = 0; n < complete; ++n) {
    const PerformanceLoadResult r = parse_performance(std::string_view(text).substr(0, n), "cut.json");
    ASSERT_FALSE(r.ok()) << "prefix of " << n << " bytes loaded";
    ASSERT_FALSE(r.errors.empty());
    ASSERT_GT(r.errors[0].position.line, 0) << n << ": " << r.errors[0].to_string();
  }
}

TEST(PerformanceIo, DeepNestingIsRejected) {
  const std::string deep = "{\"format\": \"meihua-performance\", \"version\": 1, \"name\": " +
                           std::string(200000, '[') + std::string(200000, ']') + "}";
  const PerformanceLoadResult r = parse_performance(deep, "deep.json");
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].message.find("nesting deeper than 64"), std::string::npos) << r.errors[0].to_string();
  EXPECT_EQ(r.errors[0].position.line, 1);
}

TEST(PerformanceIo, HugeInputsAreRejected) {
  // 100 MB: over the file limit before anything parses it.
  std::string huge = "{\"format\": \"meihua-performance\", \"version\": 1, \"name\": \"";
  huge.append(100u << 20, 'x');
  huge += "\"}";
  const PerformanceLoadResult big = parse_performance(huge, "huge.json");
  ASSERT_EQ(big.errors.size(), 1u);
  EXPECT_NE(big.errors[0].message.find("MiB"), std::string::npos);
  huge.clear();
  huge.shrink_to_fit();

  // A long string within the file limit.
  const std::string long_name = "{\"format\": \"meihua-performance\", \"version\": 1, \"name\": \"" +
                                std::string(100000, 'y') + "\"}";
  const PerformanceLoadResult s = parse_performance(long_name, "long.json");
  ASSERT_EQ(s.errors.size(), 1u);
  EXPECT_NE(s.errors[0].message.find("string longer than"), std::string::npos);

  // Numbers beyond int and float.
  const std::string numbers =
      "{\"format\": \"meihua-performance\", \"version\": 1, \"poles\": [{\"id\": 99999999999999, \"x\": 1e300, "
      "\"z\": 1e39, \"height\": 1, \"radius\": 1}]}";
  const PerformanceLoadResult n = parse_performance(numbers, "n.json");
  EXPECT_NE(find_error(n, "/poles/0/id"), nullptr) << all_errors(n);
  EXPECT_NE(find_error(n, "/poles/0/x"), nullptr) << all_errors(n);
  EXPECT_NE(find_error(n, "/poles/0/z"), nullptr) << all_errors(n);
}

// Random edits of a valid file: every outcome is either a performance that survives a
// save and reload unchanged, or errors that each point inside the text (a real line and
// column, a JSON pointer) with a one-line message, never more than the report limit.
TEST(PerformanceIo, GarbageGivesAPerformanceOrPositionedErrors) {
  std::mt19937 rng(3);
  const std::string text = read_text(data_path("perf_small.json"));
  const std::string alphabet = "{}[],:\"\\0123456789.eE-+truefalsn \n\t\x01\xff";
  int loaded = 0, rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string t = text;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) t[rng() % t.size()] = alphabet[rng() % alphabet.size()];
    const PerformanceLoadResult r = parse_performance(t, "fuzz.json");
    if (r.ok()) {
      ++loaded;
      const std::string saved = performance_to_json(*r.performance);
      const PerformanceLoadResult again = parse_performance(saved, "saved.json");
      ASSERT_TRUE(again.ok()) << "edit " << i << ": the saved form does not load\n" << all_errors(again);
      ASSERT_EQ(performance_to_json(*again.performance), saved) << "edit " << i;
      continue;
    }
    ++rejected;
    ASSERT_FALSE(r.performance.has_value()) << "edit " << i;
    ASSERT_FALSE(r.errors.empty()) << "edit " << i;
    ASSERT_LE(r.errors.size(), kMaxReportedErrors + 1) << "edit " << i;  // + the "more errors" line
    const int lines = 1 + static_cast<int>(std::count(t.begin(), t.end(), '\n'));
    for (const PerformanceError& e : r.errors) {
      ASSERT_EQ(e.file, "fuzz.json");
      ASSERT_FALSE(e.message.empty()) << "edit " << i;
      ASSERT_EQ(e.message.find('\n'), std::string::npos) << "edit " << i << ": " << e.message;
      if (&e == &r.errors.back() && r.errors.size() == kMaxReportedErrors + 1) continue;  // "... and N more errors"
      ASSERT_GE(e.position.line, 1) << "edit " << i << ": " << e.to_string();
      ASSERT_LE(e.position.line, lines) << "edit " << i << ": " << e.to_string();
      ASSERT_GE(e.position.col, 1) << "edit " << i << ": " << e.to_string();
      ASSERT_TRUE(e.pointer.empty() || e.pointer[0] == '/') << "edit " << i << ": " << e.to_string();
    }
  }
  // Both outcomes are exercised (a single edit often lands in a string or a number).
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

TEST(PositionIndex, PointersAndPositions) {
  const std::string text = "{\n  \"a/b\": [1,\n    {\"~k\": true}],\n  \"c\":\"\\u00e9\"\n}";
  JsonPositionIndex index;
  ASSERT_FALSE(build_json_position_index(text, index).has_value());
  EXPECT_EQ(index.find("").line, 1);
  EXPECT_EQ(index.find("/a~1b").line, 2);
  EXPECT_EQ(index.find("/a~1b").col, 10);
  EXPECT_EQ(index.find("/a~1b/0").col, 11);
  EXPECT_EQ(index.find("/a~1b/1").line, 3);
  EXPECT_EQ(index.find("/a~1b/1").col, 5);
  EXPECT_EQ(index.find("/a~1b/1/~0k").col, 12);
  EXPECT_EQ(index.find("/c").line, 4);
  EXPECT_EQ(index.find("/c").col, 7);
  // Unknown pointers fall back to the nearest known ancestor.
  EXPECT_EQ(index.find("/a~1b/1/missing").col, 5);
  EXPECT_EQ(index.find("/nothing").line, 1);
}

TEST(PositionIndex, SyntaxErrors) {
  struct Case {
    const char* text;
    int line, col;
    const char* what;
  };
  const Case cases[] = {
      {"", 1, 1, "unexpected end of file"},
      {"[1, 2,]", 1, 7, "expected a value"},
      {"{\"a\": 1,}", 1, 9, "expected a \"key\""},
      {"{\"a\" 1}", 1, 6, "expected ':'"},
      {"{\"a\": 1, \"a\": 2}", 1, 10, "duplicate key \"a\""},
      {"[01]", 1, 2, "leading zero"},
      {"[1.]", 1, 4, "digit after '.'"},
      {"[\"abc]", 1, 2, "unterminated string"},
      {"[\"a\\qb\"]", 1, 4, "invalid escape"},
      {"[\"\\ud800\"]", 1, 9, "surrogate"},
      {"[tru]", 1, 2, "invalid literal"},
      {"[1] 2", 1, 5, "after the end"},
      {"\n\n   @", 3, 4, "unexpected '@'"},
      {"[1e999]", 1, 2, "not finite"},
  };
  for (const Case& c : cases) {
    JsonPositionIndex index;
    const auto err = build_json_position_index(c.text, index);
    ASSERT_TRUE(err.has_value()) << c.text;
    EXPECT_EQ(err->position.line, c.line) << c.text << ": " << err->message;
    EXPECT_EQ(err->position.col, c.col) << c.text << ": " << err->message;
    EXPECT_NE(err->message.find(c.what), std::string::npos) << c.text << ": " << err->message;
  }
}

// ---- atomic save -------------------------------------------------------------------

TEST(PerformanceSave, WritesAndReloads) {
  const std::string dir = scratch_dir("writes");
  const Performance p = random_performance(11);
  const std::string path = dir + "/perf.json";
  ASSERT_EQ(save_performance(p, path), std::nullopt);
  EXPECT_FALSE(fs::exists(path + ".tmp"));
  const PerformanceLoadResult r = load_performance(path);
  ASSERT_TRUE(r.ok()) << all_errors(r);
  expect_same(p, *r.performance);
  // Saving over an existing file replaces it.
  Performance q = p;
  q.name = "second";
  ASSERT_EQ(save_performance(q, path), std::nullopt);
  EXPECT_EQ(load_performance(path).performance->name, "second");
}

TEST(PerformanceSave, FailureLeavesOldFileIntact) {
  const std::string dir = scratch_dir("failure");
  const Performance p = random_performance(12);
  const std::string old_text = "old contents\n";

  // The parent of the target is a regular file: nothing can be created there.
  write_text(dir + "/plain", old_text);
  const auto e1 = save_performance(p, dir + "/plain/perf.json");
  ASSERT_TRUE(e1.has_value());
  EXPECT_NE(e1->message.find("cannot save " + dir + "/plain/perf.json"), std::string::npos) << e1->message;
  EXPECT_NE(e1->message.find("Not a directory"), std::string::npos) << e1->message;
  EXPECT_EQ(read_text(dir + "/plain"), old_text);

  // The target is a directory: refused before a temporary is made.
  fs::create_directories(dir + "/folder.json/inside");
  const auto e2 = save_performance(p, dir + "/folder.json");
  ASSERT_TRUE(e2.has_value());
  EXPECT_NE(e2->message.find("is a directory, not a regular file"), std::string::npos) << e2->message;
  EXPECT_TRUE(fs::is_directory(dir + "/folder.json/inside"));
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find("meihua-tmp"), std::string::npos) << entry.path();
  }

  // The old name of the temporary is taken by a directory: it no longer matters.
  write_text(dir + "/perf.json", old_text);
  fs::create_directories(dir + "/perf.json.tmp");
  EXPECT_EQ(save_performance(p, dir + "/perf.json"), std::nullopt);
  EXPECT_TRUE(load_performance(dir + "/perf.json").ok());
}

TEST(PerformanceSave, ReadOnlyDirectory) {
  if (::geteuid() == 0) GTEST_SKIP() << "root ignores permission bits (covered by FailureLeavesOldFileIntact)";
  const std::string dir = scratch_dir("readonly");
  write_text(dir + "/perf.json", "old\n");
  ::chmod(dir.c_str(), 0555);
  const auto e = save_performance(random_performance(13), dir + "/perf.json");
  ::chmod(dir.c_str(), 0755);
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message.find("Permission denied"), std::string::npos) << e->message;
  EXPECT_EQ(read_text(dir + "/perf.json"), "old\n");
}

TEST(PerformanceSave, RefusesInvalidPerformance) {
  const std::string dir = scratch_dir("invalid");
  write_text(dir + "/perf.json", "old\n");
  Performance p = random_performance(14);
  p.timeline.track(TrackId::left_foot).keys[2].position.y = std::nanf("");
  const auto e = save_performance(p, dir + "/perf.json");
  ASSERT_TRUE(e.has_value());
  EXPECT_NE(e->message.find("/tracks/left_foot/2"), std::string::npos) << e->message;
  EXPECT_EQ(read_text(dir + "/perf.json"), "old\n");

  Performance q = random_performance(15);
  q.poles[1].height = -1.0f;
  const auto vs = check_performance(q);
  ASSERT_FALSE(vs.empty());
  EXPECT_EQ(vs[0].pointer, "/poles/1/height");
  EXPECT_TRUE(save_performance(q, dir + "/perf.json").has_value());
  EXPECT_EQ(read_text(dir + "/perf.json"), "old\n");
}

}  // namespace
}  // namespace meihua
