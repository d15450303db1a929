#include "ui/onion.h"

#include "ui/curve_view.h"

#include <algorithm>
#include <cmath>

namespace meihua::ui {
namespace {

bool sample(const EditorModel& m, const Skeleton& skeleton, double t, PoseSample& out) {
  return sample_pose(m.doc, skeleton, t, out);
}

}  // namespace

std::vector<GhostPose> onion_skin(const EditorModel& m, const Skeleton& skeleton, int count, double min_gap) {
  std::vector<GhostPose> ghosts;
  const double now = m.view.playhead;
  for (int dir : {-1, +1}) {
    double from = now;
    for (int n = 0; n < count; ++n) {
      std::optional<double> t = adjacent_key_time(m.doc, from, dir);
      while (t && std::abs(*t - from) < min_gap) t = adjacent_key_time(m.doc, *t, dir);
      if (!t) break;
      PoseSample pose;
      if (!sample(m, skeleton, *t, pose)) break;
      GhostPose g;
      g.time = *t;
      g.joints.reserve(pose.model.size());
      for (const glm::mat4& j : pose.model) g.joints.emplace_back(j[3]);
      ghosts.push_back(std::move(g));
      from = *t;
    }
  }
  return ghosts;
}

void update_trails(MotionTrails& trails, const EditorModel& m, const Skeleton& skeleton, double t0, double t1,
                   double samples_per_second) {
  if (t1 < t0) std::swap(t0, t1);
  const uint64_t revision = m.history.revision();
  if (trails.revision == revision && trails.t0 == t0 && trails.t1 == t1) return;
  trails = {};
  trails.t0 = t0;
  trails.t1 = t1;
  trails.revision = revision;
  const int n = std::clamp(static_cast<int>(std::ceil((t1 - t0) * std::max(samples_per_second, 1.0))), 1, 2000);
  const auto& left = m.doc.timeline.track(TrackId::left_foot).keys;
  const auto& right = m.doc.timeline.track(TrackId::right_foot).keys;
  PoseSample pose;
  for (int i = 0; i <= n; ++i) {
    const double t = t0 + (t1 - t0) * i / n;
    // The feet's tracks are world positions of the soles; the lion head needs the pose.
    trails.left_foot.push_back(evaluate_track(left, t, m.doc.g).position);
    trails.right_foot.push_back(evaluate_track(right, t, m.doc.g).position);
    if (sample(m, skeleton, t, pose)) trails.lion_head.push_back(pose.lion_head.translation);
  }
}

std::pair<double, double> trail_range(const EditorModel& m) {
  const double duration = std::max(m.duration(), 0.0);
  if (m.view.has_range()) return {m.view.range_in, std::min(m.view.range_out, duration)};
  // About a second either side, on a half-second grid: playback resamples the trails
  // twice a second, not every frame.
  const double t0 = std::floor((m.view.playhead - 1.0) * 2.0) / 2.0;
  return {std::clamp(t0, 0.0, duration), std::clamp(t0 + 2.5, 0.0, duration)};
}

}  // namespace meihua::ui
