// meihua core: reading a performance file (parse, locate, check). See performance_io.h.
#include "core/io/file_io.h"
#include "core/choreography/routine_edits.h"
#include "core/io/tempo_io.h"
#include "core/io/performance_check.h"
#include "core/io/performance_io.h"
#include "performance_io_internal.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <unordered_set>

namespace meihua {
namespace {

using json = JsonValue;
using namespace perf_io;

// ---- reading the document --------------------------------------------------------

std::string too_long(double seconds) {
  return "time " + format_number(seconds) + " s is past the longest performance a file may hold (" +
         format_number(kMaxPerformanceSeconds) + " s = 24 h)";
}

class Reader {
 public:
  Reader(std::string_view file, const JsonPositionIndex& index) : file_(file), index_(index) {}

  // The first errors in file order (at most a few times kMaxReportedErrors are held, so
  // a file with a million bad values costs no more memory than one with a hundred).
  std::vector<PerformanceError> errors;
  size_t error_count = 0;  // all reported so far
  size_t dropped = 0;      // reported but not kept (later in the file than those kept)

  void error(const std::string& pointer, std::string message) { error(pointer, std::move(message), index_.find(pointer)); }
  void error(const std::string& pointer, std::string message, TextPosition position) {
    PerformanceError e;
    e.file = std::string(file_);
    e.position = position;
    e.pointer = pointer;
    e.message = std::move(message);
    errors.push_back(std::move(e));
    ++error_count;
    if (errors.size() >= 4 * kMaxReportedErrors) keep_first(kMaxReportedErrors);
  }

  // Reports through error(); also takes the position when the caller has it.
  struct Reporter {
    Reader* reader;
    void operator()(const std::string& pointer, std::string message) const { reader->error(pointer, std::move(message)); }
    void operator()(const std::string& pointer, std::string message, TextPosition position) const {
      reader->error(pointer, std::move(message), position);
    }
  };
  Reporter reporter() { return Reporter{this}; }

  // Sorts the errors into file order (stable: equal positions keep their report order)
  // and keeps the first `n`.
  void keep_first(size_t n) {
    std::stable_sort(errors.begin(), errors.end(), [](const PerformanceError& a, const PerformanceError& b) {
      return a.position.line != b.position.line ? a.position.line < b.position.line : a.position.col < b.position.col;
    });
    if (errors.size() > n) {
      dropped += errors.size() - n;
      errors.resize(n);
    }
  }

  // --- typed accessors: each reports a located error and returns nullopt on a mismatch.

  std::optional<double> number(const json& v, const std::string& p) { return read_number(v, p, reporter()); }
  std::optional<float> real(const json& v, const std::string& p) {
    const auto d = number(v, p);
    if (!d) return std::nullopt;
    if (std::fabs(*d) > static_cast<double>(std::numeric_limits<float>::max())) {
      error(p, "number " + format_number(*d) + " is out of range for a 32-bit float");
      return std::nullopt;
    }
    return static_cast<float>(*d);
  }
  std::optional<float> degrees(const json& v, const std::string& p) {
    const auto d = number(v, p);
    if (!d) return std::nullopt;
    if (std::fabs(*d) > 1e6) {
      error(p, "angle " + format_number(*d) + " degrees is out of range (|angle| <= 1e6)");
      return std::nullopt;
    }
    return static_cast<float>(*d * kRadPerDeg);
  }
  std::optional<int> integer(const json& v, const std::string& p) {
    if (v.is_number_integer()) {
      // number_unsigned is also number_integer; both must fit an int.
      if (v.is_number_unsigned() ? v.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<int>::max())
                                 : (v.get<int64_t>() >= std::numeric_limits<int>::min() &&
                                    v.get<int64_t>() <= std::numeric_limits<int>::max())) {
        return static_cast<int>(v.get<int64_t>());
      }
      error(p, v.is_number_unsigned() ? "integer " + std::to_string(v.get<uint64_t>()) + " out of range"
                                      : "integer " + std::to_string(v.get<int64_t>()) + " out of range");
      return std::nullopt;
    }
    if (v.is_number() && std::trunc(v.get<double>()) == v.get<double>()) {
      // Integers beyond 64 bits arrive as floating point; they are whole, just too large.
      error(p, "integer " + format_number(v.get<double>()) + " out of range");
    } else {
      error(p, std::string("expected an integer, got ") + (v.is_number() ? "a fractional number" : v.type_name()));
    }
    return std::nullopt;
  }
  std::optional<std::string> text(const json& v, const std::string& p) {
    if (!v.is_string()) {
      error(p, std::string("expected a string, got ") + v.type_name());
      return std::nullopt;
    }
    return v.get<std::string>();
  }
  std::optional<bool> boolean(const json& v, const std::string& p) {
    if (!v.is_boolean()) {
      error(p, std::string("expected true or false, got ") + v.type_name());
      return std::nullopt;
    }
    return v.get<bool>();
  }
  bool is_object(const json& v, const std::string& p, const char* what) {
    if (v.is_object()) return true;
    error(p, std::string("expected ") + what + " (a JSON object), got " + v.type_name());
    return false;
  }
  bool is_array(const json& v, const std::string& p, const char* what) {
    if (v.is_array()) return true;
    error(p, std::string("expected ") + what + " (a JSON array), got " + v.type_name());
    return false;
  }
  std::optional<glm::vec3> vec3(const json& v, const std::string& p) {
    if (!v.is_array() || v.size() != 3) {
      error(p, std::string("expected [x, y, z] (3 numbers), got ") +
                   (v.is_array() ? "an array of " + std::to_string(v.size()) : std::string(v.type_name())));
      return std::nullopt;
    }
    glm::vec3 out;
    bool ok = true;
    for (int i = 0; i < 3; ++i) {
      const auto c = real(v[static_cast<size_t>(i)], child(p, static_cast<size_t>(i)));
      if (c) {
        out[i] = *c;
      } else {
        ok = false;
      }
    }
    return ok ? std::optional<glm::vec3>(out) : std::nullopt;
  }

  // Member `key` of object `obj` (at pointer p): nullptr when absent (an error if required).
  std::optional<JsonValue> member(const json& obj, const std::string& p, const char* key, bool required) {
    auto m = obj.find(key);
    if (!m && required) error(p, std::string("missing field \"") + key + "\"");
    return m;
  }

  void unknown_fields(const json& obj, const std::string& p, std::initializer_list<std::string_view> allowed) {
    check_known_fields(obj, p, allowed, reporter());
  }

  std::optional<std::map<std::string, float>> params(const json& v, const std::string& p) {
    if (!is_object(v, p, "parameters")) return std::nullopt;
    std::map<std::string, float> out;
    bool ok = true;
    for (auto it = v.begin(); it != v.end(); ++it) {
      if (it.key().empty()) {
        error(child(p, it.key()), "empty parameter name");
        ok = false;
        continue;
      }
      const auto f = real(it.value(), child(p, it.key()));
      if (f) {
        out[std::string(it.key())] = *f;
      } else {
        ok = false;
      }
    }
    return ok ? std::optional<std::map<std::string, float>>(std::move(out)) : std::nullopt;
  }

  // A pole reference: must name an existing pole.
  std::optional<int> pole_ref(const json& v, const std::string& p, const Performance& perf) {
    const auto id = integer(v, p);
    if (!id) return std::nullopt;
    if (!perf.find_pole(*id)) {
      error(p, "no pole with id " + std::to_string(*id) + " (the file has " + std::to_string(perf.poles.size()) +
                   " poles)");
      return std::nullopt;
    }
    return id;
  }

  void read(const json& root, Performance& perf);

 private:
  void read_poles(const json& v, const std::string& p, Performance& perf);
  void read_start(const json& v, const std::string& p, Performance& perf);
  void read_routine(const json& v, const std::string& p, Performance& perf);
  void read_tracks(const json& v, const std::string& p, Performance& perf);
  // Returns whether the key's time was read.
  bool read_key(const json& v, const std::string& p, TrackId track, Performance& perf, Key& key);
  void read_jumps(const json& v, const std::string& p, Performance& perf);
  void read_rhythm(const json& v, const std::string& p, Performance& perf);
  void read_timing(const json& v, const std::string& p, ItemTiming& timing);
  std::optional<float> exaggeration(const json& v, const std::string& p);

  int version_ = kPerformanceVersion;
  std::string_view file_;
  const JsonPositionIndex& index_;
};

void Reader::read(const json& root, Performance& perf) {
  if (!is_object(root, "", "a meihua performance")) return;
  const auto format = member(root, "", "format", true);
  if (!format) return;
  const auto format_name = text(*format, "/format");
  if (!format_name) return;
  if (*format_name != kPerformanceFormat) {
    error("/format", "unknown format " + quote_text(*format_name) + " (expected \"" + std::string(kPerformanceFormat) + "\")");
    return;
  }
  const auto version = member(root, "", "version", true);
  if (!version) return;
  const auto v = integer(*version, "/version");
  if (!v) return;
  if (*v < kOldestPerformanceVersion || *v > kPerformanceVersion) {
    error("/version", "unsupported version " + std::to_string(*v) + " (this build reads versions " +
                          std::to_string(kOldestPerformanceVersion) + " to " + std::to_string(kPerformanceVersion) +
                          ")");
    return;
  }
  version_ = *v;
  if (version_ >= 2) {
    unknown_fields(root, "", {"format", "version", "name", "fps", "g", "tempo", "audio", "rhythm", "poles", "start",
                              "routine", "tracks", "jumps", "edits"});
  } else {
    unknown_fields(root, "", {"format", "version", "name", "fps", "g", "tempo", "audio", "poles", "start", "routine",
                              "tracks", "jumps", "edits"});
  }

  if (const auto name = member(root, "", "name", false)) {
    if (auto s = text(*name, "/name")) perf.name = *s;
  }
  if (const auto fps = member(root, "", "fps", false)) {
    if (auto f = number(*fps, "/fps")) {
      if (*f <= 0.0) {
        error("/fps", "fps must be > 0, got " + format_number(*f));
      } else if (*f > kMaxFps) {
        error("/fps", "fps must be at most " + format_number(kMaxFps) + ", got " + format_number(*f));
      } else {
        perf.fps = *f;
      }
    }
  }
  if (const auto g = member(root, "", "g", false)) {
    if (auto f = number(*g, "/g")) {
      if (*f <= 0.0) {
        error("/g", "gravity g must be > 0 m/s², got " + format_number(*f));
      } else {
        perf.g = *f;
      }
    }
  }
  // Poles first: everything else refers to them.
  if (const auto poles = member(root, "", "poles", false)) read_poles(*poles, "/poles", perf);
  if (const auto start = member(root, "", "start", false)) read_start(*start, "/start", perf);
  if (const auto routine = member(root, "", "routine", false)) read_routine(*routine, "/routine", perf);
  if (const auto tracks = member(root, "", "tracks", false)) read_tracks(*tracks, "/tracks", perf);
  if (const auto jumps = member(root, "", "jumps", false)) read_jumps(*jumps, "/jumps", perf);
  if (const auto edits = member(root, "", "edits", false)) {
    read_key_edits(*edits, "/edits", perf, [this](const std::string& p, std::string m) { error(p, std::move(m)); });
  }
  read_tempo_fields(root, index_, file_, perf, errors);  // "tempo", "audio" (tempo_io.cpp)
  if (version_ >= 2) {
    if (const auto rhythm = member(root, "", "rhythm", false)) read_rhythm(*rhythm, "/rhythm", perf);
  } else {
    // Version 1 gave lengths in seconds: beats at the file's starting tempo (the default
    // tempo without a tempo map), so the items last what they lasted.
    const double bpm = perf.tempo ? perf.tempo->settings().bpm : kDefaultBpm;
    for (RoutineItem& r : perf.routine) r.beats = r.beats * bpm / 60.0;
  }
}

std::optional<float> Reader::exaggeration(const json& v, const std::string& p) {
  const auto f = number(v, p);
  if (!f) return std::nullopt;
  if (*f < 0.0 || *f > kMaxExaggeration) {
    error(p, "exaggeration must lie in [0, " + format_number(kMaxExaggeration) + "] (1 = as designed), got " +
                 format_number(*f));
    return std::nullopt;
  }
  return static_cast<float>(*f);
}

void Reader::read_rhythm(const json& v, const std::string& p, Performance& perf) {
  if (!is_object(v, p, "the rhythm controls")) return;
  unknown_fields(v, p, {"exaggerate"});
  if (const auto x = member(v, p, "exaggerate", false)) {
    if (auto f = exaggeration(*x, child(p, "exaggerate"))) perf.exaggerate = *f;
  }
}

void Reader::read_timing(const json& v, const std::string& p, ItemTiming& timing) {
  if (!is_object(v, p, "the item's timing")) return;
  unknown_fields(v, p, {"anticipation", "action", "reaction", "hold", "accent", "swing"});
  const char* names[4] = {"anticipation", "action", "reaction", "hold"};
  double* weights[4] = {&timing.anticipation, &timing.action, &timing.reaction, &timing.hold};
  for (int k = 0; k < 4; ++k) {
    if (const auto w = member(v, p, names[k], false)) {
      if (auto f = number(*w, child(p, names[k]))) {
        if (*f < 0.0 || *f > 1e6) {
          error(child(p, names[k]), std::string("phase weight ") + names[k] + " must lie in [0, 1e6], got " +
                                        format_number(*f));
        } else {
          *weights[k] = *f;
        }
      }
    }
  }
  if (const auto a = member(v, p, "accent", false)) {
    if (auto f = number(*a, child(p, "accent"))) {
      if (*f < 0.0 || *f > kMaxPerformanceSeconds) {
        error(child(p, "accent"), "accent must be a beat in [0, 86400] from the item's start, got " + format_number(*f));
      } else {
        timing.accent = *f;
      }
    }
  }
  if (const auto sw = member(v, p, "swing", false)) {
    if (auto f = number(*sw, child(p, "swing"))) {
      if (std::fabs(*f) > kMaxSwing) {
        error(child(p, "swing"), "swing must lie in [-" + format_number(kMaxSwing) + ", " + format_number(kMaxSwing) +
                                     "] of a beat, got " + format_number(*f));
      } else {
        timing.swing = *f;
      }
    }
  }
}

void Reader::read_poles(const json& v, const std::string& p, Performance& perf) {
  if (!is_array(v, p, "the list of poles")) return;
  std::map<int, std::string> seen;  // id -> pointer of its first definition
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string pp = child(p, i);
    const json& item = v[i];
    if (!is_object(item, pp, "a pole")) continue;
    unknown_fields(item, pp, {"id", "x", "z", "height", "radius"});
    Pole pole;
    bool id_ok = false;
    if (const auto id = member(item, pp, "id", true)) {
      const auto n = integer(*id, child(pp, "id"));
      if (n && *n < 0) {
        error(child(pp, "id"), "pole id must be >= 0, got " + std::to_string(*n));
      } else if (auto it = n ? seen.find(*n) : seen.end(); it != seen.end()) {
        const TextPosition first = index_.find(it->second);
        error(child(pp, "id"), "duplicate pole id " + std::to_string(*n) + " (first defined at " + it->second +
                                   (first.line > 0 ? ", line " + std::to_string(first.line) : std::string()) + ")");
      } else if (n) {
        pole.id = *n;
        seen[*n] = child(pp, "id");
        id_ok = true;
      }
    }
    for (const char* axis : {"x", "z"}) {
      if (const auto c = member(item, pp, axis, true)) {
        if (const auto f = real(*c, child(pp, axis))) (axis[0] == 'x' ? pole.ground.x : pole.ground.y) = *f;
      }
    }
    for (const char* size : {"height", "radius"}) {
      if (const auto c = member(item, pp, size, true)) {
        const auto f = real(*c, child(pp, size));
        if (f && *f <= 0.0f) {
          error(child(pp, size), std::string("pole ") + size + " must be > 0 m, got " + format_number(*f));
        } else if (f) {
          (size[0] == 'h' ? pole.height : pole.radius) = *f;
        }
      }
    }
    // A pole with a good id but a bad size still counts as existing, so references to
    // it do not add a second, misleading error (the load fails anyway).
    if (id_ok) perf.poles.push_back(pole);
  }
}

void Reader::read_start(const json& v, const std::string& p, Performance& perf) {
  if (!is_object(v, p, "the start stance")) return;
  unknown_fields(v, p, {"left_pole", "right_pole", "yaw_deg"});
  if (const auto l = member(v, p, "left_pole", false)) {
    if (auto id = pole_ref(*l, child(p, "left_pole"), perf)) perf.start_left_pole = *id;
  }
  if (const auto r = member(v, p, "right_pole", false)) {
    if (auto id = pole_ref(*r, child(p, "right_pole"), perf)) perf.start_right_pole = *id;
  }
  if (const auto y = member(v, p, "yaw_deg", false)) {
    if (auto a = degrees(*y, child(p, "yaw_deg"))) perf.start_yaw = *a;
  }
}

void Reader::read_routine(const json& v, const std::string& p, Performance& perf) {
  if (!is_array(v, p, "the routine")) return;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string pp = child(p, i);
    const json& item = v[i];
    if (!is_object(item, pp, "a routine item")) continue;
    if (version_ >= 2) {
      unknown_fields(item, pp, {"kind", "name", "left_pole", "right_pole", "beats", "v0", "high_arc", "exaggerate",
                                "timing", "params"});
    } else {
      unknown_fields(item, pp, {"kind", "name", "left_pole", "right_pole", "duration", "v0", "high_arc", "params"});
    }
    RoutineItem r;
    if (const auto kind = member(item, pp, "kind", true)) {
      if (auto s = text(*kind, child(pp, "kind"))) {
        if (*s == "action") {
          r.kind = RoutineItem::Kind::action;
        } else if (*s == "jump") {
          r.kind = RoutineItem::Kind::jump;
        } else if (*s == "gesture") {
          r.kind = RoutineItem::Kind::gesture;
        } else {
          error(child(pp, "kind"), "unknown routine kind " + quote_text(*s) + " (known: action, jump, gesture)");
        }
      }
    }
    if (const auto name = member(item, pp, "name", true)) {
      if (auto s = text(*name, child(pp, "name"))) {
        if (s->empty()) {
          error(child(pp, "name"), "empty name");
        } else {
          r.name = *s;
        }
      }
    }
    if (const auto l = member(item, pp, "left_pole", false)) {
      if (auto id = pole_ref(*l, child(pp, "left_pole"), perf)) r.left_pole = *id;
    }
    if (const auto rp = member(item, pp, "right_pole", false)) {
      if (auto id = pole_ref(*rp, child(pp, "right_pole"), perf)) r.right_pole = *id;
    }
    if (version_ < 2) {
      // Seconds; Reader::read converts them to beats once the tempo is known.
      if (const auto d = member(item, pp, "duration", false)) {
        if (auto f = number(*d, child(pp, "duration"))) {
          if (*f < 0.0) {
            error(child(pp, "duration"), "duration must be >= 0 s, got " + format_number(*f));
          } else if (*f > kMaxPerformanceSeconds) {
            error(child(pp, "duration"), too_long(*f));
          } else {
            r.beats = *f;
          }
        }
      }
    } else if (const auto b = member(item, pp, "beats", false)) {
      if (auto f = number(*b, child(pp, "beats"))) {
        if (*f < 0.0) {
          error(child(pp, "beats"), "length must be >= 0 beats (0: the posers' defaults), got " + format_number(*f));
        } else if (*f > kMaxPerformanceSeconds) {
          error(child(pp, "beats"), "length " + format_number(*f) + " beats is past the longest performance a file "
                                    "may hold (86400 beats)");
        } else {
          r.beats = *f;
        }
      }
    }
    if (const auto x = member(item, pp, "exaggerate", false)) {
      if (auto f = exaggeration(*x, child(pp, "exaggerate"))) r.exaggerate = *f;
    }
    if (const auto tm = member(item, pp, "timing", false)) {
      read_timing(*tm, child(pp, "timing"), r.timing);
      if (r.beats > 0.0 && r.timing.accent > r.beats) {
        error(child(child(pp, "timing"), "accent"), "accent at beat " + format_number(r.timing.accent) +
                                                       " is past the item's end (" + format_number(r.beats) +
                                                       " beats)");
      }
    }
    if (const auto v0 = member(item, pp, "v0", false)) {
      if (auto f = real(*v0, child(pp, "v0"))) {
        if (*f <= 0.0f) {
          error(child(pp, "v0"), "jump speed v0 must be > 0 m/s, got " + format_number(*f));
        } else {
          r.jump.v0 = *f;
        }
      }
    }
    if (const auto h = member(item, pp, "high_arc", false)) {
      if (auto b = boolean(*h, child(pp, "high_arc"))) r.jump.high_arc = *b;
    }
    if (const auto prm = member(item, pp, "params", false)) {
      if (auto m = params(*prm, child(pp, "params"))) r.params = std::move(*m);
    }
    perf.routine.push_back(std::move(r));
  }
}

void Reader::read_tracks(const json& v, const std::string& p, Performance& perf) {
  if (!is_object(v, p, "the tracks")) return;
  for (auto it = v.begin(); it != v.end(); ++it) {
    const std::string tp = child(p, it.key());
    const auto id = parse_track(it.key());
    if (!id) {
      std::string list;
      for (int t = 0; t < kTrackCount; ++t) list += (t ? ", " : "") + std::string(track_name(static_cast<TrackId>(t)));
      error(tp, "unknown track " + quote_text(it.key()) + " (known: " + list + ")");
      continue;
    }
    const json& keys = it.value();
    if (!is_array(keys, tp, "a list of keys")) continue;
    Track& track = perf.timeline.track(*id);
    track.keys.reserve(track.keys.size() + keys.size());
    std::optional<double> previous;
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::string kp = child(tp, i);
      if (!is_object(keys[i], kp, "a key")) continue;
      Key key;
      const size_t errors_before = error_count;
      const bool time_ok = read_key(keys[i], kp, *id, perf, key);
      if (time_ok && previous && key.time < *previous) {
        error(child(kp, "t"), "time goes backwards (" + format_number(key.time) + " after " +
                                  format_number(*previous) + ")");
      } else if (time_ok && previous && key.time == *previous) {
        error(child(kp, "t"), "two keys at time " + format_number(key.time) +
                                  " (times must increase strictly along a track)");
      }
      if (time_ok) previous = key.time;
      if (error_count == errors_before) track.keys.push_back(std::move(key));
    }
  }
}

bool Reader::read_key(const json& v, const std::string& p, TrackId track, Performance& perf, Key& key) {
  const bool swivel = is_swivel_track(track);
  if (swivel) {
    unknown_fields(v, p, {"t", "poser", "swivel_deg", "yaw_deg", "interp", "ease", "pole", "group", "params"});
  } else {
    unknown_fields(v, p, {"t", "poser", "position", "yaw_deg", "interp", "ease", "pole", "group", "params"});
  }
  bool time_ok = false;
  if (const auto t = member(v, p, "t", true)) {
    if (auto f = number(*t, child(p, "t"))) {
      if (*f < 0.0) {
        error(child(p, "t"), "time must be >= 0 s, got " + format_number(*f));
      } else if (*f > kMaxPerformanceSeconds) {
        error(child(p, "t"), too_long(*f));
      } else {
        key.time = *f;
        time_ok = true;
      }
    }
  }
  if (const auto poser = member(v, p, "poser", true)) {
    if (auto s = text(*poser, child(p, "poser"))) {
      if (auto ps = parse_poser(*s)) {
        key.poser = *ps;
      } else {
        error(child(p, "poser"), "unknown poser " + quote_text(*s) + " (known: PF1-PF3, PT1-PT3, PH1-PH4, manual)");
      }
    }
  }
  if (swivel) {
    if (const auto a = member(v, p, "swivel_deg", true)) {
      if (auto r = degrees(*a, child(p, "swivel_deg"))) key.position = glm::vec3(*r, 0.0f, 0.0f);
    }
  } else if (const auto pos = member(v, p, "position", true)) {
    if (auto xyz = vec3(*pos, child(p, "position"))) key.position = *xyz;
  }
  if (const auto y = member(v, p, "yaw_deg", false)) {
    if (auto a = degrees(*y, child(p, "yaw_deg"))) key.yaw = *a;
  }
  if (const auto interp = member(v, p, "interp", false)) {
    if (auto s = text(*interp, child(p, "interp"))) {
      if (auto in = parse_interp(*s)) {
        key.interp = *in;
      } else {
        error(child(p, "interp"), "unknown interp " + quote_text(*s) + " (known: bezier, hold, ballistic)");
      }
    }
  }
  if (const auto ease = member(v, p, "ease", false)) {
    const std::string ep = child(p, "ease");
    if (!ease->is_array() || ease->size() != 4) {
      error(ep, "expected [x1, y1, x2, y2] (4 numbers)");
    } else {
      float c[4] = {};
      bool ok = true;
      for (size_t i = 0; i < 4; ++i) {
        const auto f = real((*ease)[i], child(ep, i));
        if (!f) {
          ok = false;
        } else {
          c[i] = *f;
        }
      }
      if (ok) {
        const Ease e{c[0], c[1], c[2], c[3]};
        if (!e.valid()) {
          error(ep, "ease handles x1 and x2 must lie in [0, 1], got x1 = " + format_number(c[0]) + ", x2 = " +
                        format_number(c[2]));
        } else {
          key.ease = e;
        }
      }
    }
  }
  if (const auto pole = member(v, p, "pole", false)) {
    if (auto id = pole_ref(*pole, child(p, "pole"), perf)) key.pole = *id;
  }
  if (const auto group = member(v, p, "group", false)) {
    if (auto n = integer(*group, child(p, "group"))) {
      if (*n < 0) {
        error(child(p, "group"), "group must be >= 0 (omit it for none), got " + std::to_string(*n));
      } else {
        key.group = *n;
      }
    }
  }
  if (const auto prm = member(v, p, "params", false)) {
    if (auto m = params(*prm, child(p, "params"))) key.params = std::move(*m);
  }
  return time_ok;
}

void Reader::read_jumps(const json& v, const std::string& p, Performance& perf) {
  if (!is_array(v, p, "the list of jumps")) return;
  double previous_start = -1.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string jp = child(p, i);
    const json& item = v[i];
    if (!is_object(item, jp, "a jump span")) continue;
    unknown_fields(item, jp, {"anticipate_start", "takeoff", "landing", "recover_end", "routine_index", "from_pole",
                              "to_pole"});
    JumpSpan span;
    const size_t errors_before = error_count;
    const char* names[4] = {"anticipate_start", "takeoff", "landing", "recover_end"};
    double* fields[4] = {&span.anticipate_start, &span.takeoff, &span.landing, &span.recover_end};
    for (int k = 0; k < 4; ++k) {
      if (const auto t = member(item, jp, names[k], true)) {
        if (auto f = number(*t, child(jp, names[k]))) {
          if (*f < 0.0) {
            error(child(jp, names[k]), "time must be >= 0 s, got " + format_number(*f));
          } else if (*f > kMaxPerformanceSeconds) {
            error(child(jp, names[k]), too_long(*f));
          } else if (k > 0 && error_count == errors_before && *f < *fields[k - 1]) {
            error(child(jp, names[k]), std::string(names[k]) + " (" + format_number(*f) + ") comes before " +
                                           names[k - 1] + " (" + format_number(*fields[k - 1]) + ")");
          } else {
            *fields[k] = *f;
          }
        }
      }
    }
    if (errors.size() == errors_before && span.anticipate_start < previous_start) {
      error(child(jp, "anticipate_start"), "jumps must be in time order (" + format_number(span.anticipate_start) +
                                               " after " + format_number(previous_start) + ")");
    }
    if (const auto r = member(item, jp, "routine_index", false)) {
      if (auto n = integer(*r, child(jp, "routine_index"))) {
        if (*n < 0 || static_cast<size_t>(*n) >= perf.routine.size()) {
          error(child(jp, "routine_index"), "routine_index " + std::to_string(*n) + " is outside the routine (" +
                                                std::to_string(perf.routine.size()) + " items)");
        } else {
          span.routine_index = *n;
        }
      }
    }
    if (const auto f = member(item, jp, "from_pole", false)) {
      if (auto id = pole_ref(*f, child(jp, "from_pole"), perf)) span.from_pole = *id;
    }
    if (const auto t = member(item, jp, "to_pole", false)) {
      if (auto id = pole_ref(*t, child(jp, "to_pole"), perf)) span.to_pole = *id;
    }
    if (error_count == errors_before) {
      previous_start = span.anticipate_start;
      perf.timeline.jumps.push_back(span);
    }
  }
}


}  // namespace

TextPosition JsonPositionIndex::find(std::string_view pointer) const { return document.find(pointer); }

std::optional<JsonSyntaxError> build_json_position_index(std::string_view text, JsonPositionIndex& index) {
  return parse_json_document(text, index.document);
}

PerformanceLoadResult parse_performance(std::string_view text, std::string_view file_name) {
  PerformanceLoadResult result;
  auto whole_file_error = [&](std::string message) {
    result.errors.push_back({{"", std::move(message)}, std::string(file_name), {}});
    return result;
  };
  if (text.size() > kMaxPerformanceFileBytes) {
    return whole_file_error("the file is " + std::to_string(text.size()) + " bytes, more than the " +
                            std::to_string(kMaxPerformanceFileBytes) + " bytes (" +
                            std::to_string(kMaxPerformanceFileBytes >> 20) + " MiB) a performance file may hold");
  }
  JsonPositionIndex index;
  if (auto syntax = build_json_position_index(text, index)) {
    result.errors.push_back({{syntax->pointer, syntax->message}, std::string(file_name), syntax->position});
    return result;
  }
  Reader reader(file_name, index);
  Performance perf;
  try {
    reader.read(index.document.root(), perf);
  } catch (const std::bad_alloc&) {
    throw;  // out of memory is the caller's to report, not a problem of the file
  } catch (const std::exception& e) {
    reader.error("", std::string("internal error while reading: ") + e.what());
  }
  if (reader.error_count == 0) {
    // Structure and references are sound: now what generating and sampling rely on.
    check_performance_meaning(perf, [&](const std::string& pointer, std::string message) {
      reader.error(pointer, std::move(message));
    });
  }
  reader.keep_first(kMaxReportedErrors);
  if (reader.dropped > 0) {
    reader.errors.push_back({{"", "... and " + std::to_string(reader.dropped) + " more errors"}, std::string(file_name), {}});
  }
  result.errors = std::move(reader.errors);
  if (result.errors.empty()) result.performance = std::move(perf);
  return result;
}

PerformanceLoadResult load_performance(const std::string& path, std::string* text_out) {
  PerformanceLoadResult result;
  auto fail = [&](std::string message) {
    result.errors.push_back({{"", std::move(message)}, path, {}});
    return result;
  };
  std::string text;
  if (auto why = read_regular_file(path, kMaxPerformanceFileBytes, text)) return fail(why->message);
  result = parse_performance(text, path);
  if (text_out) *text_out = std::move(text);
  return result;
}


}  // namespace meihua
