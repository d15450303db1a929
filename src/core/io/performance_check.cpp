#include "core/io/performance_check.h"

#include "core/choreography/action_graph.h"
#include "core/io/performance_io.h"
#include "performance_io_internal.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdio>

namespace meihua {
namespace {

using namespace perf_io;

std::string known_actions(const ActionGraph& g, bool skip_jumps) {
  std::string known;
  for (const GraphAction& a : g.actions) {
    bool jump = false;
    for (const auto& [kind, id] : g.jumps) jump = jump || id == a.id;
    if (skip_jumps && jump) continue;
    known += (known.empty() ? "" : ", ") + a.id;
  }
  return known;
}

// 4 significant digits: "100.2", "0.4" (the figures are for a reader, not a round trip).
std::string approx(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string quoted(const std::string& s) { return "\"" + (s.size() > 64 ? s.substr(0, 64) + "..." : s) + "\""; }

void check_routine(const Performance& perf, const std::function<void(const std::string&, std::string)>& report) {
  const ActionGraph& stance = stance_graph();
  const ActionGraph& hand = hand_graph();
  for (size_t i = 0; i < perf.routine.size(); ++i) {
    const RoutineItem& r = perf.routine[i];
    const std::string p = child(child("/routine", i), "name");
    switch (r.kind) {
      case RoutineItem::Kind::action: {
        std::string jump_kind;
        for (const auto& [kind, id] : stance.jumps) {
          if (id == r.name) jump_kind = kind;
        }
        if (!jump_kind.empty()) {
          report(p, "stance action " + quoted(r.name) + " is a jump: write it as a jump item (\"" + jump_kind + "\")");
        } else if (!stance.find_action(r.name)) {
          report(p, "unknown stance action " + quoted(r.name) + " (known: " + known_actions(stance, true) + ")");
        }
        break;
      }
      case RoutineItem::Kind::jump:
        if (!stance.jumps.count(r.name)) {
          std::string known;
          for (const auto& [kind, id] : stance.jumps) known += (known.empty() ? "" : ", ") + kind;
          report(p, "unknown jump kind " + quoted(r.name) + " (known: " + known + ")");
        }
        break;
      case RoutineItem::Kind::gesture:
        if (!hand.find_action(r.name)) {
          report(p, "unknown gesture " + quoted(r.name) + " (known: " + known_actions(hand, false) + ")");
        }
        break;
    }
  }
}

void check_feet(const Performance& perf, const std::function<void(const std::string&, std::string)>& report) {
  for (TrackId id : {TrackId::left_foot, TrackId::right_foot}) {
    const Track& track = perf.timeline.track(id);
    for (size_t i = 0; i < track.keys.size(); ++i) {
      const Key& k = track.keys[i];
      if (k.pole < 0) continue;
      const Pole* pole = perf.find_pole(k.pole);
      if (!pole) continue;  // reported where the file is read
      const double dx = static_cast<double>(k.position.x) - pole->ground.x;
      const double dz = static_cast<double>(k.position.z) - pole->ground.y;
      const double off_axis = std::sqrt(dx * dx + dz * dz);
      const double off_top = std::fabs(static_cast<double>(k.position.y) - pole->height);
      if (off_axis > static_cast<double>(pole->radius + kPoleTolerance) ||
          off_top > static_cast<double>(kPoleTolerance)) {
        report(child(child(child("/tracks", track_name(id)), i), "pole"),
               "the key stands on pole " + std::to_string(k.pole) + " but its sole is " + approx(off_axis) +
                   " m from the pole's axis and " + approx(off_top) + " m from its top (at most " +
                   approx(static_cast<double>(pole->radius + kPoleTolerance)) + " and " +
                   approx(static_cast<double>(kPoleTolerance)) + " m)");
      }
    }
  }
}

void check_flights(const Performance& perf, const std::function<void(const std::string&, std::string)>& report) {
  for (int t = 0; t < kTrackCount; ++t) {
    const TrackId id = static_cast<TrackId>(t);
    if (is_swivel_track(id)) continue;
    const Track& track = perf.timeline.track(id);
    for (size_t i = 0; i + 1 < track.keys.size(); ++i) {
      const Key& a = track.keys[i];
      if (a.interp != Interp::ballistic) continue;
      const Key& b = track.keys[i + 1];
      const glm::dvec3 d = glm::dvec3(b.position) - glm::dvec3(a.position);
      const double distance = glm::length(d);
      const double span = b.time - a.time;  // > 0: times increase strictly
      // The launch velocity that lands on b after span under gravity g.
      const glm::dvec3 v = d / span + glm::dvec3(0.0, 0.5 * perf.g * span, 0.0);
      const double speed = glm::length(v);
      const std::string p = child(child(child("/tracks", track_name(id)), i + 1), "position");
      if (distance > kMaxBallisticDistance) {
        report(p, "a ballistic flight of " + approx(distance) + " m from the key before (at most " +
                      approx(kMaxBallisticDistance) + " m)");
      } else if (speed > kMaxBallisticSpeed) {
        report(p, "the ballistic flight from the key before needs a launch speed of " + approx(speed) +
                      " m/s (at most " + approx(kMaxBallisticSpeed) + " m/s)");
      }
    }
  }
}

}  // namespace

void check_performance_meaning(const Performance& performance,
                               const std::function<void(const std::string&, std::string)>& report) {
  check_routine(performance, report);
  check_feet(performance, report);
  check_flights(performance, report);
}

}  // namespace meihua
