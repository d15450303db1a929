#include "core/timeline.h"
#include "core/performance.h"

#include <algorithm>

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
  const auto it = std::upper_bound(keys.begin(), keys.end(), t, [](double v, const Key& k) { return v < k.time; });
  return static_cast<int>(it - keys.begin()) - 1;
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
