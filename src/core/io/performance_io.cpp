// meihua core: the performance file's error text, in-memory check and safe save.
// Reading is in performance_read.cpp, writing in performance_write.cpp, the file system
// work in file_io.cpp.
#include "core/io/file_io.h"
#include "core/io/performance_io.h"
#include "performance_io_internal.h"

#include <cmath>

namespace meihua {
namespace {

using namespace perf_io;

void check_finite(const Performance& perf, std::vector<PerformanceError>& errors) {
  auto bad = [&](std::string pointer, std::string what) {
    PerformanceError e;
    e.file = "<memory>";
    e.pointer = std::move(pointer);
    e.message = std::move(what);
    errors.push_back(std::move(e));
  };
  auto fin = [](double v) { return std::isfinite(v); };
  if (!fin(perf.fps)) bad("/fps", "not a finite number");
  if (!fin(perf.g)) bad("/g", "not a finite number");
  if (!fin(perf.start_yaw)) bad("/start/yaw_deg", "not a finite number");
  if (!fin(perf.exaggerate)) bad("/rhythm/exaggerate", "not a finite number");
  for (size_t i = 0; i < perf.poles.size(); ++i) {
    const Pole& p = perf.poles[i];
    if (!fin(p.ground.x) || !fin(p.ground.y) || !fin(p.height) || !fin(p.radius)) {
      bad(child("/poles", i), "pole has a non-finite number");
    }
  }
  for (size_t i = 0; i < perf.routine.size(); ++i) {
    const RoutineItem& r = perf.routine[i];
    bool ok = fin(r.beats) && fin(r.jump.v0) && fin(r.exaggerate) && fin(r.timing.anticipation) &&
              fin(r.timing.action) && fin(r.timing.reaction) && fin(r.timing.hold) && fin(r.timing.accent) &&
              fin(r.timing.swing);
    for (const auto& [k, v] : r.params) ok = ok && fin(v);
    if (!ok) bad(child("/routine", i), "routine item has a non-finite number");
  }
  for (int t = 0; t < kTrackCount; ++t) {
    const Track& track = perf.timeline.tracks[static_cast<size_t>(t)];
    for (size_t i = 0; i < track.keys.size(); ++i) {
      const Key& k = track.keys[i];
      bool ok = fin(k.time) && fin(k.position.x) && fin(k.position.y) && fin(k.position.z) && fin(k.yaw) &&
                fin(k.ease.x1) && fin(k.ease.y1) && fin(k.ease.x2) && fin(k.ease.y2);
      for (const auto& [name, v] : k.params) ok = ok && fin(v);
      if (!ok) bad(child(child("/tracks", track_name(static_cast<TrackId>(t))), i), "key has a non-finite number");
    }
  }
  for (size_t i = 0; i < perf.timeline.jumps.size(); ++i) {
    const JumpSpan& j = perf.timeline.jumps[i];
    if (!fin(j.anticipate_start) || !fin(j.takeoff) || !fin(j.landing) || !fin(j.recover_end)) {
      bad(child("/jumps", i), "jump span has a non-finite time");
    }
  }
}


}  // namespace

std::string PerformanceError::to_string() const {
  // Appended piece by piece (GCC 12's -Wrestrict misreads `":" + std::to_string(..)` here).
  std::string out = file;
  if (position.line > 0) {
    out += ':';
    out += std::to_string(position.line);
    out += ':';
    out += std::to_string(position.col);
  }
  out += ": ";
  if (position.line > 0 || !pointer.empty()) {
    out += pointer.empty() ? std::string_view("/") : std::string_view(pointer);
    out += ": ";
  }
  out += message;
  return out;
}


std::vector<PerformanceError> check_performance(const Performance& performance) {
  std::vector<PerformanceError> errors;
  check_finite(performance, errors);
  if (!errors.empty()) return errors;
  PerformanceLoadResult r = parse_performance(performance_to_json(performance), "<memory>");
  return std::move(r.errors);
}


std::optional<Error> save_performance(const Performance& performance, const std::string& path) {
  const std::vector<PerformanceError> problems = check_performance(performance);
  if (!problems.empty()) {
    return "not saving " + path + ": the performance is invalid: " + problems.front().to_string();
  }
  return write_file_atomically(path, performance_to_json(performance));
}


}  // namespace meihua
