// meihua core: writing a performance file in its canonical form. See performance_io.h.
#include "core/io/performance_io.h"
#include "core/choreography/routine_edits.h"
#include "core/io/tempo_io.h"
#include "performance_io_internal.h"

#include <charconv>
#include <cmath>
#include <cstdio>

namespace meihua {
namespace {

using namespace perf_io;

// ---- writing ------------------------------------------------------------------------

// Shortest decimal degrees that read back (deg * pi/180, rounded to float) to `radians`.
std::string format_degrees(float radians) {
  if (!std::isfinite(radians) || radians == 0.0f) return "0";
  const double deg = static_cast<double>(radians) * kDegPerRad;
  char buf[64];
  for (int precision = 1; precision <= 17; ++precision) {
    const auto r = std::to_chars(buf, buf + sizeof buf, deg, std::chars_format::general, precision);
    double back = 0.0;
    std::from_chars(buf, r.ptr, back);
    // Printed again shortest, so 30 is "30", not "3e+01".
    if (static_cast<float>(back * kRadPerDeg) == radians) return format_number(back);
  }
  return format_number(deg);
}

// Appends `"name": ` after a separator; `first` tracks whether a comma is needed.
struct ObjectWriter {
  std::string& out;
  bool first = true;
  void field(std::string_view name) {
    if (!first) out += ", ";
    first = false;
    write_string(out, name);
    out += ": ";
  }
  void number(std::string_view name, double v) { field(name); out += format_number(v); }
  void real(std::string_view name, float v) { field(name); out += format_number(v); }
  void integer(std::string_view name, int v) { field(name); out += std::to_string(v); }
  void degrees(std::string_view name, float v) { field(name); out += format_degrees(v); }
  void string(std::string_view name, std::string_view v) { field(name); write_string(out, v); }
  void boolean(std::string_view name, bool v) { field(name); out += v ? "true" : "false"; }
  void params(std::string_view name, const std::map<std::string, float>& m) {
    field(name);
    out += '{';
    bool f = true;
    for (const auto& [k, val] : m) {
      if (!f) out += ", ";
      f = false;
      write_string(out, k);
      out += ": ";
      out += format_number(val);
    }
    out += '}';
  }
};

bool same_ease(const Ease& a, const Ease& b) { return a.x1 == b.x1 && a.y1 == b.y1 && a.x2 == b.x2 && a.y2 == b.y2; }

void write_key(std::string& out, const Key& k, TrackId track) {
  out += '{';
  ObjectWriter w{out};
  w.number("t", k.time);
  w.string("poser", poser_name(k.poser));
  if (is_swivel_track(track)) {
    w.degrees("swivel_deg", k.position.x);
  } else {
    w.field("position");
    out += '[' + format_number(k.position.x) + ", " + format_number(k.position.y) + ", " + format_number(k.position.z) + ']';
  }
  if (k.yaw != 0.0f) w.degrees("yaw_deg", k.yaw);
  if (k.interp != Interp::bezier) w.string("interp", interp_name(k.interp));
  if (!same_ease(k.ease, Key{}.ease)) {
    w.field("ease");
    out += '[' + format_number(k.ease.x1) + ", " + format_number(k.ease.y1) + ", " + format_number(k.ease.x2) + ", " +
           format_number(k.ease.y2) + ']';
  }
  if (k.pole >= 0) w.integer("pole", k.pole);
  if (k.group >= 0) w.integer("group", k.group);
  if (!k.params.empty()) w.params("params", k.params);
  out += '}';
}

// Every number a file would hold, for the non-finite check before saving.

}  // namespace

std::string format_number(double value) {
  if (!std::isfinite(value) || value == 0.0) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, r.ptr);
}

std::string format_number(float value) {
  if (!std::isfinite(value) || value == 0.0f) return "0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, value);
  // The reader parses numbers as doubles and rounds them to float; make sure that trip
  // lands on the same float (decimal -> double -> float rounds twice).
  double back = 0.0;
  std::from_chars(buf, r.ptr, back);
  if (static_cast<float>(back) == value) return std::string(buf, r.ptr);
  return format_number(static_cast<double>(value));
}


std::string performance_to_json(const Performance& perf) {
  std::string out;
  out.reserve(256 + perf.timeline.key_count() * 96);
  out += "{\n";
  out += "  \"format\": ";
  write_string(out, kPerformanceFormat);
  out += ",\n  \"version\": " + std::to_string(kPerformanceVersion) + ",\n";
  out += "  \"name\": ";
  write_string(out, perf.name);
  out += ",\n  \"fps\": " + format_number(perf.fps) + ",\n";
  out += "  \"g\": " + format_number(perf.g) + ",\n";
  write_tempo_fields(out, perf);  // "tempo", "audio" (tempo_io.cpp)
  if (perf.exaggerate != 1.0f) out += "  \"rhythm\": {\"exaggerate\": " + format_number(perf.exaggerate) + "},\n";

  out += "  \"poles\": [";
  for (size_t i = 0; i < perf.poles.size(); ++i) {
    const Pole& p = perf.poles[i];
    out += i ? ",\n    {" : "\n    {";
    ObjectWriter w{out};
    w.integer("id", p.id);
    w.real("x", p.ground.x);
    w.real("z", p.ground.y);
    w.real("height", p.height);
    w.real("radius", p.radius);
    out += '}';
  }
  out += perf.poles.empty() ? "],\n" : "\n  ],\n";

  out += "  \"start\": {";
  {
    ObjectWriter w{out};
    if (perf.start_left_pole >= 0) w.integer("left_pole", perf.start_left_pole);
    if (perf.start_right_pole >= 0) w.integer("right_pole", perf.start_right_pole);
    w.degrees("yaw_deg", perf.start_yaw);
  }
  out += "},\n";

  out += "  \"routine\": [";
  const RoutineItem default_item;
  for (size_t i = 0; i < perf.routine.size(); ++i) {
    const RoutineItem& r = perf.routine[i];
    out += i ? ",\n    {" : "\n    {";
    ObjectWriter w{out};
    w.string("kind", routine_kind_name(r.kind));
    w.string("name", r.name);
    if (r.left_pole >= 0) w.integer("left_pole", r.left_pole);
    if (r.right_pole >= 0) w.integer("right_pole", r.right_pole);
    if (r.beats != 0.0) w.number("beats", r.beats);
    const bool jump = r.kind == RoutineItem::Kind::jump;
    if (jump || r.jump.v0 != default_item.jump.v0) w.real("v0", r.jump.v0);
    if (jump || r.jump.high_arc != default_item.jump.high_arc) w.boolean("high_arc", r.jump.high_arc);
    if (r.exaggerate != 1.0f) w.real("exaggerate", r.exaggerate);
    if (!r.timing.is_default()) {
      w.field("timing");
      out += '{';
      ObjectWriter t{out};
      if (r.timing.anticipation != 0.0) t.number("anticipation", r.timing.anticipation);
      if (r.timing.action != 0.0) t.number("action", r.timing.action);
      if (r.timing.reaction != 0.0) t.number("reaction", r.timing.reaction);
      if (r.timing.hold != 0.0) t.number("hold", r.timing.hold);
      if (r.timing.accent >= 0.0) t.number("accent", r.timing.accent);
      if (r.timing.swing != 0.0) t.number("swing", r.timing.swing);
      out += '}';
    }
    if (!r.params.empty()) w.params("params", r.params);
    out += '}';
  }
  out += perf.routine.empty() ? "],\n" : "\n  ],\n";

  out += "  \"tracks\": {";
  for (int t = 0; t < kTrackCount; ++t) {
    const TrackId id = static_cast<TrackId>(t);
    const Track& track = perf.timeline.track(id);
    out += t ? ",\n    " : "\n    ";
    write_string(out, track_name(id));
    out += ": [";
    for (size_t i = 0; i < track.keys.size(); ++i) {
      out += i ? ",\n      " : "\n      ";
      write_key(out, track.keys[i], id);
    }
    out += track.keys.empty() ? "]" : "\n    ]";
  }
  out += "\n  },\n";

  out += "  \"jumps\": [";
  for (size_t i = 0; i < perf.timeline.jumps.size(); ++i) {
    const JumpSpan& j = perf.timeline.jumps[i];
    out += i ? ",\n    {" : "\n    {";
    ObjectWriter w{out};
    w.number("anticipate_start", j.anticipate_start);
    w.number("takeoff", j.takeoff);
    w.number("landing", j.landing);
    w.number("recover_end", j.recover_end);
    if (j.routine_index >= 0) w.integer("routine_index", j.routine_index);
    if (j.from_pole >= 0) w.integer("from_pole", j.from_pole);
    if (j.to_pole >= 0) w.integer("to_pole", j.to_pole);
    out += '}';
  }
  out += perf.timeline.jumps.empty() ? "]" : "\n  ]";
  append_key_edits_json(out, perf.edits);
  out += "\n}\n";
  return out;
}

}  // namespace meihua
