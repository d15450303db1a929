#include "core/choreography/jump_retime.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace meihua {

double& span_field(JumpSpan& s, int field) {
  switch (field) {
    case 0: return s.anticipate_start;
    case 1: return s.takeoff;
    case 2: return s.landing;
    default: return s.recover_end;
  }
}

void order_span(JumpSpan& s) {
  s.takeoff = std::max(s.takeoff, s.anticipate_start);
  s.landing = std::max(s.landing, s.takeoff);
  s.recover_end = std::max(s.recover_end, s.landing);
}

int key_near(std::span<const Key> keys, double t, double tolerance) {
  const int i = find_segment(keys, t + tolerance);
  if (i >= 0 && std::abs(keys[static_cast<size_t>(i)].time - t) <= tolerance) return i;
  return -1;
}

void retime_flight(Performance& doc, double takeoff, double landing, double new_flight, double same_instant) {
  const double old_flight = landing - takeoff;
  const double shift = new_flight - old_flight;
  const double scale = old_flight > 0.0 ? new_flight / old_flight : 1.0;
  auto remap = [&](double t) {
    if (t >= landing - same_instant) return t + shift;
    if (t > takeoff + same_instant) return takeoff + (t - takeoff) * scale;
    return t;
  };
  const std::vector<Key> old_pelvis = doc.timeline.track(TrackId::pelvis).keys;
  for (Track& track : doc.timeline.tracks) {
    for (Key& k : track.keys) k.time = remap(k.time);
  }
  for (JumpSpan& s : doc.timeline.jumps) {
    for (int f = 0; f < 4; ++f) span_field(s, f) = remap(span_field(s, f));
    order_span(s);
  }
  // The new path: one ballistic segment from the pelvis at takeoff to the pelvis at landing.
  const int ia = key_near(old_pelvis, takeoff, same_instant);
  const int ib = key_near(old_pelvis, landing, same_instant);
  if (ia < 0 || ib <= ia + 1) return;  // no mid-flight pelvis keys: nothing to reshape
  Key a = old_pelvis[static_cast<size_t>(ia)];
  Key b = old_pelvis[static_cast<size_t>(ib)];
  a.time = takeoff;
  a.interp = Interp::ballistic;
  b.time = takeoff + new_flight;
  const std::vector<Key> path{a, b};
  for (TrackId id : {TrackId::pelvis, TrackId::left_foot, TrackId::right_foot}) {
    for (Key& k : doc.timeline.track(id).keys) {
      if (k.time <= takeoff + same_instant || k.time >= takeoff + new_flight - same_instant) continue;
      const double old_t = takeoff + (k.time - takeoff) / scale;
      const glm::vec3 delta = evaluate_track(path, k.time, doc.g).position - evaluate_track(old_pelvis, old_t, doc.g).position;
      k.position += delta;
    }
  }
}

}  // namespace meihua
