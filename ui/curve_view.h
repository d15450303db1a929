// meihua editor: what the curve editor shows (no ImGui): the time and value range of the
// plot, which channels are drawn, and where the Bezier handles of a segment sit.
//
// The view follows its subject: when the shown track, the channels or the active key
// change (a click, a box select, an inserted or pasted key) it frames the new subject, so
// the plot never keeps the range of a key that is no longer the one being edited.
#pragma once

#include "ui/editor_model.h"

#include <glm/glm.hpp>

#include <optional>

namespace meihua::ui {

// Channels of a track's value: position x, y, z and the yaw (degrees in the plot).
enum CurveChannel : int { kChannelX = 0, kChannelY = 1, kChannelZ = 2, kChannelYaw = 3, kChannelCount = 4 };
// A set of channels (bit c = channel c).
using ChannelMask = unsigned;
constexpr ChannelMask channel_bit(int c) { return 1u << static_cast<unsigned>(c); }
constexpr ChannelMask kChannelsXyz = channel_bit(kChannelX) | channel_bit(kChannelY) | channel_bit(kChannelZ);

// The plotted value of a key or track value on channel c (yaw in degrees; swivel tracks
// keep their angle in position.x, shown in degrees as channel x).
float channel_value(TrackId track, const glm::vec3& position, float yaw, int c);
// The channel with the widest range over keys [first, last] (what moves most there).
int auto_channel(const std::vector<Key>& keys, TrackId track, size_t first, size_t last);

struct CurveView {
  double t0 = 0.0, t1 = 1.0;  // seconds across the plot
  float v0 = 0.0f, v1 = 1.0f; // values bottom to top
  // What the range was framed for.
  TrackId track = TrackId::kCount;
  ChannelMask channels = 0;
  std::optional<KeyRef> focus;  // the active key it was framed around, if any
};

// Frames `view` on `track`'s `channels`: around the active key and its neighbours when the
// active key is on that track and !whole_track, else the whole track.
void frame_curve_view(CurveView& view, const EditorModel& model, TrackId track, ChannelMask channels, bool whole_track);
// Reframes when the subject changed since the view was framed (another track, other
// channels, or another active key on the track). Returns true when it reframed.
bool follow_curve_subject(CurveView& view, const EditorModel& model, TrackId track, ChannelMask channels);

// A segment's two Bezier handles in (time, value) coordinates of channel c: handle 1 hangs
// off key a, handle 2 off key b. The value scale is the segment's value change; a flat
// segment has none, so its handles lie on the (flat) curve and `drag_scale` (a quarter of
// the view's value span) only says how far a vertical drag moves them.
struct SegmentHandles {
  glm::dvec2 anchor1, handle1, anchor2, handle2;  // (t, v)
  float value_scale = 1.0f;  // value change per unit of handle y when dragging (never 0)
};
SegmentHandles segment_handles(const Key& a, const Key& b, TrackId track, int channel, float view_value_span);

// The time of the nearest key on any track strictly before (dir < 0) or after (dir > 0)
// t, or nullopt when there is none.
std::optional<double> adjacent_key_time(const Performance& doc, double t, int dir);

}  // namespace meihua::ui
