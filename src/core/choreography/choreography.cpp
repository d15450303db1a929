#include "core/choreography/choreography.h"

#include "core/choreography/builder.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace meihua {
using choreography_builder::Builder;
using choreography_builder::choreo_param;
using choreography_builder::kParams;
using choreography_builder::poser_duration;

std::span<const ChoreographyParam> choreography_params() { return kParams; }

double default_action_duration(std::string_view prev_action, std::string_view action) {
  const ActionGraph& g = stance_graph();
  std::vector<int> nodes;
  if (!PlanJob{&g, std::string(prev_action), std::string(action), &nodes, nullptr}.run()) return -1.0;
  double natural = 0.0;
  for (int n : nodes) natural += poser_duration(g.nodes[static_cast<size_t>(n)].posers[0].poser);
  return natural;
}

double default_jump_duration(double flight) {
  const PoserParams none;
  return 2 * poser_duration(Poser::PT1) + choreo_param(none, "anticipate") + choreo_param(none, "push") +
         choreo_param(none, "recover") + flight;
}

std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton,
                                                   std::vector<ChoreographyState>* states) {
  Builder b(performance, performance.routine, skeleton);
  Timeline out;
  if (auto e = b.run(&out, states)) return e;
  performance.timeline = std::move(out);
  performance.reports = std::move(b.reports);
  performance.reports.resize(performance.routine.size());
  return std::nullopt;
}

std::optional<Error> generate_timeline(Performance& performance, const Skeleton& skeleton) {
  return generate_timeline(performance, skeleton, nullptr);
}

std::optional<Error> regenerate_from(Performance& performance, const Skeleton& skeleton, size_t first,
                                                 std::vector<ChoreographyState>* states) {
  if (!states || states->size() != performance.routine.size() + 1 || first > performance.routine.size()) {
    // Nothing to resume from: the whole routine.
    return generate_timeline(performance, skeleton, states);
  }
  if (first == 0) return generate_timeline(performance, skeleton, states);
  const ChoreographyState& from = (*states)[first];
  Timeline kept;
  for (size_t t = 0; t < kept.tracks.size(); ++t) {
    const auto& keys = performance.timeline.tracks[t].keys;
    if (from.keys[t] > keys.size()) return generate_timeline(performance, skeleton, states);
    kept.tracks[t].keys.assign(keys.begin(), keys.begin() + static_cast<std::ptrdiff_t>(from.keys[t]));
  }
  if (from.jumps > performance.timeline.jumps.size()) return generate_timeline(performance, skeleton, states);
  kept.jumps.assign(performance.timeline.jumps.begin(),
                    performance.timeline.jumps.begin() + static_cast<std::ptrdiff_t>(from.jumps));
  std::vector<ChoreographyState> fresh(states->begin(), states->end());
  Builder b(performance, performance.routine, skeleton);
  Timeline out;
  if (auto e = b.resume(first, from, std::move(kept), &out, &fresh)) return e;
  performance.timeline = std::move(out);
  std::vector<ItemReport> reports = std::move(b.reports);
  reports.resize(performance.routine.size());
  for (size_t i = 0; i < first && i < performance.reports.size(); ++i) reports[i] = performance.reports[i];
  performance.reports = std::move(reports);
  *states = std::move(fresh);
  return std::nullopt;
}

std::optional<Error> generate_item(const Performance& stage, const RoutineItem& item, int routine_index,
                                               const Skeleton& skeleton, ChoreographyState& state, Timeline& timeline) {
  Builder b(stage, std::span<const RoutineItem>(&item, 1), skeleton, routine_index);
  return b.one(state, timeline);
}

std::optional<ChoreographyState> start_state(const Performance& stage, const Skeleton& skeleton, Timeline* keys) {
  Performance empty = stage_of(stage);
  std::vector<ChoreographyState> states;
  if (generate_timeline(empty, skeleton, &states)) return std::nullopt;
  if (keys) *keys = std::move(empty.timeline);
  return states.front();
}

std::optional<Error> generate_timeline(Performance& performance) {
  static const Skeleton skeleton;
  return generate_timeline(performance, skeleton);
}

std::optional<Error> check_reach(const Performance& perf, const Skeleton& sk, double step) {
  return check_reach(perf, sk, step, 0.0, perf.timeline.duration());
}

std::optional<Error> check_reach(const Performance& perf, const Skeleton& sk, double step, double t0, double t1) {
  const Timeline& tl = perf.timeline;
  if (!(step > 0.0)) return "check_reach: step must be > 0";
  std::vector<double> times;
  for (double i = std::max(0.0, std::ceil(t0 / step - 1e-9));; i += 1.0) {
    const double t = i * step;
    if (t > t1 + 1e-9) break;
    times.push_back(t);
  }
  for (const Track& tr : tl.tracks) {
    for (const Key& k : tr.keys) {
      if (k.time >= t0 - 1e-9 && k.time <= t1 + 1e-9) times.push_back(k.time);
    }
  }
  const float leg = leg_length(sk), arm = arm_length(sk);
  const float leg_fold = std::fabs(sk.bone_length(joint::left_knee) - sk.bone_length(joint::left_ankle)) + 0.01f;
  const float arm_fold = std::fabs(sk.bone_length(joint::left_elbow) - sk.bone_length(joint::left_wrist)) + 0.01f;
  const auto& pelvis_keys = tl.track(TrackId::pelvis).keys;
  for (double t : times) {
    if (!pelvis_keys.empty()) {
      const TrackValue pelvis = evaluate_track(pelvis_keys, t, perf.g);
      for (Side s : {Side::left, Side::right}) {
        const auto& keys = tl.track(s == Side::left ? TrackId::left_foot : TrackId::right_foot).keys;
        if (keys.empty()) continue;
        const TrackValue foot = evaluate_track(keys, t, perf.g);
        const float d = leg_distance(sk, pelvis.position, pelvis.yaw, s, foot.position, foot.yaw);
        if (d > 0.97f * leg + 1e-4f || d < leg_fold) {
          return std::string(s == Side::left ? "left" : "right") + fmt::format(" leg at t = {:.3f} s: {:.3f} of its length", t, d / leg);
        }
      }
    }
    for (Side s : {Side::left, Side::right}) {
      const auto& keys = tl.track(s == Side::left ? TrackId::left_hand : TrackId::right_hand).keys;
      if (keys.empty()) continue;
      const glm::vec3 palm = evaluate_track(keys, t, perf.g).position;
      const float d = glm::length(palm - shoulder_in_heading_frame(sk, s));
      const float grip = glm::length(sk.grip_offset(s));
      if (d + grip > 0.97f * arm + 1e-4f || d - grip < arm_fold) {
        return std::string(s == Side::left ? "left" : "right") +
               fmt::format(" arm at t = {:.3f} s: palm {:.3f} m from the shoulder (arm {:.3f} m)", t, d, arm);
      }
    }
  }
  return std::nullopt;
}

}  // namespace meihua
