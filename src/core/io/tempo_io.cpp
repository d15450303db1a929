#include "core/io/tempo_io.h"

#include "performance_io_internal.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace meihua {
namespace {

using json = JsonValue;

class TempoReader {
 public:
  TempoReader(const JsonPositionIndex& index, std::string_view file, std::vector<PerformanceError>& errors)
      : index_(index), file_(file), errors_(errors) {}

  void error(const std::string& pointer, std::string message) {
    errors_.push_back({{pointer, std::move(message)}, std::string(file_), index_.find(pointer)});
  }

  auto reporter() {
    return [this](const std::string& pointer, std::string message) { error(pointer, std::move(message)); };
  }
  std::optional<double> number(const json& v, const std::string& p) { return perf_io::read_number(v, p, reporter()); }
  void unknown_fields(const json& obj, const std::string& p, std::initializer_list<std::string_view> allowed) {
    perf_io::check_known_fields(obj, p, allowed, reporter());
  }

  void read_tempo(const json& v, Performance& perf) {
    const std::string p = "/tempo";
    if (!v.is_object()) {
      error(p, std::string("expected the tempo map (a JSON object), got ") + v.type_name());
      return;
    }
    unknown_fields(v, p, {"bpm", "first_beat", "beats_per_bar", "changes"});
    const size_t before = errors_.size();
    TempoSettings s;
    if (const auto it = v.find("bpm"); !it) {
      error(p, "missing field \"bpm\"");
    } else if (auto d = number(*it, p + "/bpm")) {
      s.bpm = *d;
    }
    if (const auto it = v.find("first_beat")) {
      if (auto d = number(*it, p + "/first_beat")) s.first_beat = *d;
    }
    if (const auto it = v.find("beats_per_bar")) {
      if (!it->is_number_integer()) {
        error(p + "/beats_per_bar", std::string("expected an integer, got ") +
                                        (it->is_number() ? "a fractional number" : it->type_name()));
      } else if (it->is_number_unsigned() ? it->get<uint64_t>() > 1000u
                                          : (it->get<int64_t>() < -1000 || it->get<int64_t>() > 1000)) {
        error(p + "/beats_per_bar", "beats per bar must lie in [1, " + std::to_string(kMaxBeatsPerBar) + "]");
      } else {
        s.beats_per_bar = static_cast<int>(it->get<int64_t>());
      }
    }
    if (const auto it = v.find("changes")) {
      const std::string cp = p + "/changes";
      if (!it->is_array()) {
        error(cp, std::string("expected the tempo changes (a JSON array), got ") + it->type_name());
      } else if (it->size() > kMaxTempoChanges) {
        error(cp, "at most " + std::to_string(kMaxTempoChanges) + " tempo changes, got " + std::to_string(it->size()));
      } else {
        for (size_t i = 0; i < it->size(); ++i) {
          const json c = (*it)[i];
          const std::string ip = cp + "/" + std::to_string(i);
          if (!c.is_object()) {
            error(ip, std::string("expected a tempo change {\"beat\": B, \"bpm\": X}, got ") + c.type_name());
            continue;
          }
          unknown_fields(c, ip, {"beat", "bpm"});
          TempoChange change;
          bool ok = true;
          for (const char* key : {"beat", "bpm"}) {
            const auto f = c.find(key);
            if (!f) {
              error(ip, std::string("missing field \"") + key + "\"");
              ok = false;
            } else if (auto d = number(*f, ip + "/" + key)) {
              (key[1] == 'e' ? change.beat : change.bpm) = *d;
            } else {
              ok = false;
            }
          }
          if (ok) s.changes.push_back(change);
        }
      }
    }
    if (errors_.size() != before) return;
    // The value checks, shared with the editor: one located error for the first problem.
    if (auto problem = check_tempo(s)) {
      error(problem->pointer, problem->message);
      return;
    }
    perf.tempo = TempoMap(std::move(s));
  }

  void read_audio(const json& v, Performance& perf) {
    const std::string p = "/audio";
    if (!v.is_string()) {
      error(p, std::string("expected the audio file's path (a string), got ") + v.type_name());
      return;
    }
    const std::string path = v.get<std::string>();
    if (path.empty()) {
      error(p, "empty audio path (omit \"audio\" for none)");
      return;
    }
    for (char c : path) {
      if (static_cast<unsigned char>(c) < 0x20) {
        error(p, "the audio path holds a control character");
        return;
      }
    }
    perf.audio = path;
  }

 private:
  const JsonPositionIndex& index_;
  std::string_view file_;
  std::vector<PerformanceError>& errors_;
};

}  // namespace

void read_tempo_fields(const JsonValue& root, const JsonPositionIndex& index, std::string_view file,
                       Performance& perf, std::vector<PerformanceError>& errors) {
  if (!root.is_object()) return;
  TempoReader reader(index, file, errors);
  if (const auto it = root.find("tempo")) reader.read_tempo(*it, perf);
  if (const auto it = root.find("audio")) reader.read_audio(*it, perf);
}

void write_tempo_fields(std::string& out, const Performance& perf) {
  if (perf.tempo) {
    const TempoSettings& s = perf.tempo->settings();
    out += "  \"tempo\": {\"bpm\": " + format_number(s.bpm) + ", \"first_beat\": " + format_number(s.first_beat) +
           ", \"beats_per_bar\": " + std::to_string(s.beats_per_bar);
    if (!s.changes.empty()) {
      out += ", \"changes\": [";
      for (size_t i = 0; i < s.changes.size(); ++i) {
        out += (i ? ", " : "");
        out += "{\"beat\": " + format_number(s.changes[i].beat) + ", \"bpm\": " + format_number(s.changes[i].bpm) + "}";
      }
      out += "]";
    }
    out += "},\n";
  }
  if (!perf.audio.empty()) {
    out += "  \"audio\": ";
    perf_io::write_string(out, perf.audio);
    out += ",\n";
  }
}

std::string resolve_audio_path(std::string_view performance_path, std::string_view audio) {
  if (audio.empty()) return {};
  if (audio.front() == '/') return std::string(audio);
  const size_t slash = performance_path.rfind('/');
  if (slash == std::string_view::npos) return std::string(audio);
  return std::string(performance_path.substr(0, slash + 1)) + std::string(audio);
}

}  // namespace meihua
