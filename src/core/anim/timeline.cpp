#include "core/anim/timeline.h"
#include "core/performance.h"
#include "core/anim/transform.h"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace meihua {
namespace {

constexpr std::array<std::string_view, kTrackCount> kTrackNames{
    "pelvis", "left_foot", "right_foot", "left_hand", "right_hand",
    "left_arm_swivel", "right_arm_swivel", "left_leg_swivel", "right_leg_swivel"};
constexpr std::array<std::string_view, kPoserCount> kPoserNames{
    "PF1", "PF2", "PF3", "PT1", "PT2", "PT3", "PH1", "PH2", "PH3", "PH4", "manual"};
constexpr std::array<std::string_view, 3> kInterpNames{"bezier", "hold", "ballistic"};

template <typename Enum, size_t N>
std::optional<Enum> parse_name(const std::array<std::string_view, N>& names, std::string_view name) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

}  // namespace

std::string_view track_name(TrackId track) { return kTrackNames[static_cast<size_t>(track)]; }
std::optional<TrackId> parse_track(std::string_view name) { return parse_name<TrackId>(kTrackNames, name); }
bool is_swivel_track(TrackId track) { return track >= TrackId::left_arm_swivel && track < TrackId::kCount; }

std::string_view poser_name(Poser poser) { return kPoserNames[static_cast<size_t>(poser)]; }
std::optional<Poser> parse_poser(std::string_view name) { return parse_name<Poser>(kPoserNames, name); }

std::string_view interp_name(Interp interp) { return kInterpNames[static_cast<size_t>(interp)]; }
std::optional<Interp> parse_interp(std::string_view name) { return parse_name<Interp>(kInterpNames, name); }

Timeline::Timeline() {
  for (int i = 0; i < kTrackCount; ++i) tracks[static_cast<size_t>(i)].id = static_cast<TrackId>(i);
}

double Timeline::duration() const {
  double d = 0.0;
  for (const Track& t : tracks) {
    if (!t.keys.empty()) d = std::max(d, t.keys.back().time);
  }
  return d;
}

size_t Timeline::key_count() const {
  size_t n = 0;
  for (const Track& t : tracks) n += t.keys.size();
  return n;
}

int find_segment(std::span<const Key> keys, double t) {
  // The first key after t, as std::upper_bound finds it, but with every other probe
  // placed where t falls between the ends of the range by time (interpolation) rather
  // than in its middle: keys come at a fairly even pace, so a seek in 10 000 keys takes
  // about three probes instead of fourteen, each of them a cache miss. The bisections in
  // between keep the worst case at twice the binary search's; a short range (in cache,
  // where a division costs more than a probe) is bisected only. Any probe inside the
  // range narrows it the same way, so the answer is upper_bound's.
  constexpr size_t kShort = 32;
  size_t lo = 0, hi = keys.size();  // keys before lo are at or before t, from hi on after
  for (bool interpolate = true; lo < hi; interpolate = !interpolate) {
    size_t m = lo + (hi - lo) / 2;
    if (interpolate && hi - lo > kShort) {
      const double t0 = keys[lo].time, t1 = keys[hi - 1].time;
      if (t1 > t0) {
        const double last = static_cast<double>(hi - 1 - lo);
        double at = (t - t0) / (t1 - t0) * last;
        at = at > 0.0 ? (at < last ? at : last) : 0.0;  // NaN goes to 0
        m = lo + static_cast<size_t>(at);
      }
    }
    if (t < keys[m].time) {
      hi = m;
    } else {
      lo = m + 1;
    }
  }
  return static_cast<int>(lo) - 1;
}

int find_segment(std::span<const Key> keys, double t, int hint) {
  const int n = static_cast<int>(keys.size());
  // Segment i holds t when keys[i].time <= t (or i = -1) and t < keys[i + 1].time (or
  // i + 1 = n): for keys in increasing time exactly one i does, the binary search's.
  auto holds = [&](int i) {
    return (i < 0 || keys[static_cast<size_t>(i)].time <= t) && (i + 1 >= n || t < keys[static_cast<size_t>(i) + 1].time);
  };
  if (hint >= -1 && hint < n) {
    if (holds(hint)) return hint;
    if (hint + 1 < n && holds(hint + 1)) return hint + 1;
  }
  return find_segment(keys, t);
}

namespace {

// Eased fractions already found at one time, by time fraction and ease: the tracks of one
// poser group share key times and eases, so their segments ease alike. The key is
// compared bit for bit, so a hit returns exactly what ease() would.
class EaseShare {
 public:
  double ease(const Ease& e, double u) {
    for (int i = 0; i < count_; ++i) {
      if (std::memcmp(&keys_[i].u, &u, sizeof u) == 0 && std::memcmp(&keys_[i].ease, &e, sizeof e) == 0) return f_[i];
    }
    const double f = meihua::ease(e, u);
    if (count_ < kTrackCount) {
      keys_[count_] = {u, e};
      f_[count_++] = f;
    }
    return f;
  }

 private:
  struct Key {
    double u;
    Ease ease;
  };
  std::array<Key, kTrackCount> keys_;  // (no initialisers: only the first count_ are read)
  std::array<double, kTrackCount> f_;
  int count_ = 0;
};
static_assert(sizeof(Ease) == 4 * sizeof(float), "Ease compared as four floats, no padding");

// evaluate_track, easing through `ease_fn(ease, u)`.
template <class EaseFn>
TrackValue evaluate(std::span<const Key> keys, double t, double g, int hint, EaseFn&& ease_fn) {
  TrackValue out;
  if (keys.empty()) return out;
  const int i = find_segment(keys, t, hint);
  if (i < 0 || i + 1 >= static_cast<int>(keys.size()) || keys[static_cast<size_t>(i)].interp == Interp::hold) {
    const Key& k = keys[static_cast<size_t>(std::max(i, 0))];
    out.position = k.position;
    out.yaw = k.yaw;
    out.segment = i;
    return out;
  }
  const Key& a = keys[static_cast<size_t>(i)];
  const Key& b = keys[static_cast<size_t>(i) + 1];
  const double span = b.time - a.time;
  const double u = span > 0.0 ? std::clamp((t - a.time) / span, 0.0, 1.0) : 1.0;
  // Shorter way round.
  const float yaw_delta = remainder_turn(b.yaw - a.yaw);
  out.segment = i;
  if (a.interp == Interp::ballistic) {
    // p(tau) = p0 + v tau + a tau^2 / 2 with v chosen so p(span) = p1.
    const double tau = u * span;
    const glm::dvec3 p0(a.position), p1(b.position);
    const glm::dvec3 acc(0.0, -g, 0.0);
    const glm::dvec3 v = span > 0.0 ? (p1 - p0) / span - acc * (0.5 * span) : glm::dvec3(0.0);
    out.position = glm::vec3(p0 + v * tau + acc * (0.5 * tau * tau));
    out.fraction = static_cast<float>(u);
    out.yaw = a.yaw + yaw_delta * static_cast<float>(u);
    return out;
  }
  // In double until the result (docs/design.md §4.3).
  const double f = ease_fn(a.ease, u);
  const glm::dvec3 p0(a.position);
  out.fraction = static_cast<float>(f);
  out.position = glm::vec3(p0 + (glm::dvec3(b.position) - p0) * f);
  out.yaw = static_cast<float>(static_cast<double>(a.yaw) + static_cast<double>(yaw_delta) * f);
  return out;
}

}  // namespace

TrackValue evaluate_track(std::span<const Key> keys, double t, double g) { return evaluate_track(keys, t, g, -2); }

TrackValue evaluate_track(std::span<const Key> keys, double t, double g, int hint) {
  return evaluate(keys, t, g, hint, [](const Ease& e, double u) { return ease(e, u); });
}

void evaluate_tracks(const Timeline& timeline, double t, double g, std::span<TrackValue, kTrackCount> values) {
  EaseShare share;
  for (size_t i = 0; i < static_cast<size_t>(kTrackCount); ++i) {
    values[i] = evaluate(timeline.tracks[i].keys, t, g, values[i].segment,
                         [&](const Ease& e, double u) { return share.ease(e, u); });
  }
}

std::string_view routine_kind_name(RoutineItem::Kind kind) {
  switch (kind) {
    case RoutineItem::Kind::action: return "action";
    case RoutineItem::Kind::jump: return "jump";
    case RoutineItem::Kind::gesture: return "gesture";
  }
  return "unknown";
}

const Pole* Performance::find_pole(int id) const {
  for (const Pole& p : poles) {
    if (p.id == id) return &p;
  }
  return nullptr;
}

}  // namespace meihua
