#include "core/performance_io.h"

#include "core/routine_edits.h"

#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <unordered_set>

namespace meihua {
namespace {

using nlohmann::json;

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
constexpr double kMaxFps = 1000.0;

// ---- JSON pointers ------------------------------------------------------------------

void append_pointer_token(std::string& pointer, std::string_view token) {
  pointer += '/';
  for (char c : token) {
    if (c == '~') {
      pointer += "~0";
    } else if (c == '/') {
      pointer += "~1";
    } else {
      pointer += c;
    }
  }
}

std::string child(const std::string& pointer, std::string_view token) {
  std::string out = pointer;
  append_pointer_token(out, token);
  return out;
}

std::string child(const std::string& pointer, size_t index) { return child(pointer, std::to_string(index)); }

// ---- the position index: one recursive-descent pass over the text -------------------

class Indexer {
 public:
  Indexer(std::string_view text, JsonPositionIndex& index) : text_(text), index_(index) {}

  std::optional<JsonSyntaxError> run() {
    if (text_.size() >= 3 && text_.substr(0, 3) == "\xEF\xBB\xBF") {
      return fail("the file starts with a byte-order mark; save it as UTF-8 without BOM");
    }
    skip_ws();
    if (!value(0)) return error_;
    skip_ws();
    if (pos_ < text_.size()) return fail("unexpected text after the end of the JSON document");
    return std::nullopt;
  }

 private:
  TextPosition here() const { return {line_, static_cast<int>(pos_ - line_start_) + 1}; }

  std::optional<JsonSyntaxError> fail(std::string message) {
    error_ = JsonSyntaxError{here(), pointer_, std::move(message)};
    return error_;
  }
  bool fail_at(TextPosition at, std::string message) {
    error_ = JsonSyntaxError{at, pointer_, std::move(message)};
    return false;
  }
  bool fail_here(std::string message) { return fail_at(here(), std::move(message)); }

  void skip_ws() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++pos_;
        ++line_;
        line_start_ = pos_;
      } else if (c == ' ' || c == '\t' || c == '\r') {
        ++pos_;
      } else {
        break;
      }
    }
  }

  static std::string describe(char c) {
    if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned char>(c));
      return std::string("byte ") + buf;
    }
    return std::string("'") + c + "'";
  }

  bool value(int depth) {
    if (pos_ >= text_.size()) return fail_here("unexpected end of file: expected a value");
    index_.positions.insert_or_assign(pointer_, here());
    const char c = text_[pos_];
    switch (c) {
      case '{': return object(depth + 1);
      case '[': return array(depth + 1);
      case '"': {
        std::string ignored;
        return string(ignored);
      }
      case 't': return literal("true");
      case 'f': return literal("false");
      case 'n': return literal("null");
      default:
        if (c == '-' || (c >= '0' && c <= '9')) return number();
        return fail_here("unexpected " + describe(c) + ": expected a value");
    }
  }

  bool literal(std::string_view word) {
    if (text_.substr(pos_, word.size()) != word) {
      return fail_here("invalid literal (expected '" + std::string(word) + "')");
    }
    pos_ += word.size();
    return true;
  }

  bool number() {
    const size_t start = pos_;
    const TextPosition at = here();
    auto digit = [&] { return pos_ < text_.size() && text_[pos_] >= '0' && text_[pos_] <= '9'; };
    if (text_[pos_] == '-') ++pos_;
    if (!digit()) return fail_here("invalid number: expected a digit");
    if (text_[pos_] == '0') {
      ++pos_;
      if (digit()) return fail_at(at, "invalid number: leading zero");
    } else {
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      if (!digit()) return fail_here("invalid number: expected a digit after '.'");
      while (digit()) ++pos_;
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      if (!digit()) return fail_here("invalid number: expected a digit in the exponent");
      while (digit()) ++pos_;
    }
    // JSON can spell numbers no double holds (1e999): reject them here, with a position,
    // rather than let them become infinities or parser exceptions later.
    double v = 0.0;
    const auto r = std::from_chars(text_.data() + start, text_.data() + pos_, v);
    if (r.ec == std::errc::result_out_of_range) {
      const std::string copy(text_.substr(start, pos_ - start));
      const double w = std::strtod(copy.c_str(), nullptr);
      if (!std::isfinite(w)) {
        std::string shown = copy.size() > 24 ? copy.substr(0, 24) + "..." : copy;
        return fail_at(at, "number " + shown + " is not finite (too large for a double)");
      }
    }
    return true;
  }

  static void append_utf8(std::string& out, uint32_t cp) {
    if (cp < 0x80) {
      out += static_cast<char>(cp);
    } else if (cp < 0x800) {
      out += static_cast<char>(0xC0 | (cp >> 6));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
      out += static_cast<char>(0xE0 | (cp >> 12));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (cp >> 18));
      out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (cp & 0x3F));
    }
  }

  bool hex4(uint32_t& out) {
    out = 0;
    for (int k = 0; k < 4; ++k) {
      if (pos_ >= text_.size()) return fail_here("unterminated \\u escape");
      const char c = text_[pos_];
      uint32_t d = 0;
      if (c >= '0' && c <= '9') {
        d = static_cast<uint32_t>(c - '0');
      } else if (c >= 'a' && c <= 'f') {
        d = static_cast<uint32_t>(c - 'a' + 10);
      } else if (c >= 'A' && c <= 'F') {
        d = static_cast<uint32_t>(c - 'A' + 10);
      } else {
        return fail_here("invalid \\u escape: expected 4 hex digits");
      }
      out = out * 16 + d;
      ++pos_;
    }
    return true;
  }

  // Decodes the string at pos_ into `out` (object keys need their real text).
  bool string(std::string& out) {
    const TextPosition at = here();
    ++pos_;  // opening quote
    const size_t start = pos_;
    while (true) {
      if (pos_ >= text_.size()) return fail_at(at, "unterminated string");
      if (pos_ - start > kMaxJsonStringBytes) {
        return fail_at(at, "string longer than " + std::to_string(kMaxJsonStringBytes) + " bytes");
      }
      const char c = text_[pos_];
      if (c == '"') {
        ++pos_;
        return true;
      }
      if (static_cast<unsigned char>(c) < 0x20) {
        return fail_here(c == '\n' ? "unterminated string (newline inside a string)" : "control character in a string");
      }
      if (c != '\\') {
        out += c;
        ++pos_;
        continue;
      }
      ++pos_;
      if (pos_ >= text_.size()) return fail_at(at, "unterminated string");
      const char e = text_[pos_++];
      switch (e) {
        case '"': out += '"'; break;
        case '\\': out += '\\'; break;
        case '/': out += '/'; break;
        case 'b': out += '\b'; break;
        case 'f': out += '\f'; break;
        case 'n': out += '\n'; break;
        case 'r': out += '\r'; break;
        case 't': out += '\t'; break;
        case 'u': {
          uint32_t cp = 0;
          if (!hex4(cp)) return false;
          if (cp >= 0xD800 && cp <= 0xDBFF) {
            if (text_.substr(pos_, 2) != "\\u") return fail_here("unpaired UTF-16 surrogate in \\u escape");
            pos_ += 2;
            uint32_t lo = 0;
            if (!hex4(lo)) return false;
            if (lo < 0xDC00 || lo > 0xDFFF) return fail_here("unpaired UTF-16 surrogate in \\u escape");
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
          } else if (cp >= 0xDC00 && cp <= 0xDFFF) {
            return fail_here("unpaired UTF-16 surrogate in \\u escape");
          }
          append_utf8(out, cp);
          break;
        }
        default:
          pos_ -= 2;  // at the backslash
          return fail_here("invalid escape \\" + std::string(1, e) + " in a string");
      }
    }
  }

  bool object(int depth) {
    if (depth > kMaxJsonDepth) return fail_here("nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    ++pos_;
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == '}') {
      ++pos_;
      return true;
    }
    std::unordered_set<std::string> keys;
    const size_t base = pointer_.size();
    while (true) {
      skip_ws();
      if (pos_ >= text_.size()) return fail_here("unexpected end of file inside an object");
      if (text_[pos_] != '"') return fail_here("unexpected " + describe(text_[pos_]) + ": expected a \"key\" string");
      const TextPosition key_at = here();
      std::string key;
      if (!string(key)) return false;
      if (!keys.insert(key).second) return fail_at(key_at, "duplicate key \"" + key + "\"");
      skip_ws();
      if (pos_ >= text_.size() || text_[pos_] != ':') return fail_here("expected ':' after the key \"" + key + "\"");
      ++pos_;
      skip_ws();
      append_pointer_token(pointer_, key);
      if (!value(depth)) return false;
      pointer_.resize(base);
      skip_ws();
      if (pos_ >= text_.size()) return fail_here("unexpected end of file inside an object: expected ',' or '}'");
      if (text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (text_[pos_] == '}') {
        ++pos_;
        return true;
      }
      return fail_here("unexpected " + describe(text_[pos_]) + ": expected ',' or '}' after an object member");
    }
  }

  bool array(int depth) {
    if (depth > kMaxJsonDepth) return fail_here("nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    ++pos_;
    skip_ws();
    if (pos_ < text_.size() && text_[pos_] == ']') {
      ++pos_;
      return true;
    }
    const size_t base = pointer_.size();
    for (size_t i = 0;; ++i) {
      skip_ws();
      append_pointer_token(pointer_, std::to_string(i));
      if (!value(depth)) return false;
      pointer_.resize(base);
      skip_ws();
      if (pos_ >= text_.size()) return fail_here("unexpected end of file inside an array: expected ',' or ']'");
      if (text_[pos_] == ',') {
        ++pos_;
        continue;
      }
      if (text_[pos_] == ']') {
        ++pos_;
        return true;
      }
      return fail_here("unexpected " + describe(text_[pos_]) + ": expected ',' or ']' after an array element");
    }
  }

  std::string_view text_;
  JsonPositionIndex& index_;
  size_t pos_ = 0;
  int line_ = 1;
  size_t line_start_ = 0;
  std::string pointer_;
  JsonSyntaxError error_;
};

TextPosition position_of_byte(std::string_view text, size_t byte) {
  TextPosition p{1, 1};
  size_t line_start = 0;
  byte = std::min(byte, text.size());
  for (size_t i = 0; i < byte; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      line_start = i + 1;
    }
  }
  p.col = static_cast<int>(byte - line_start) + 1;
  return p;
}

// ---- reading the document --------------------------------------------------------

std::string quote_text(std::string_view s) {
  std::string out = "\"";
  for (char c : s.substr(0, 64)) out += (static_cast<unsigned char>(c) < 0x20) ? '?' : c;
  if (s.size() > 64) out += "...";
  return out + "\"";
}

class Reader {
 public:
  Reader(std::string_view file, const JsonPositionIndex& index) : file_(file), index_(index) {}

  std::vector<PerformanceError> errors;

  void error(const std::string& pointer, std::string message) {
    PerformanceError e;
    e.file = std::string(file_);
    e.position = index_.find(pointer);
    e.pointer = pointer;
    e.message = std::move(message);
    errors.push_back(std::move(e));
  }

  // --- typed accessors: each reports a located error and returns nullopt on a mismatch.

  std::optional<double> number(const json& v, const std::string& p) {
    if (!v.is_number()) {
      error(p, std::string("expected a number, got ") + v.type_name());
      return std::nullopt;
    }
    const double d = v.get<double>();
    if (!std::isfinite(d)) {
      error(p, "not a finite number");
      return std::nullopt;
    }
    return d;
  }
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
      error(p, "integer out of range");
      return std::nullopt;
    }
    error(p, std::string("expected an integer, got ") + (v.is_number() ? "a fractional number" : v.type_name()));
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
  const json* member(const json& obj, const std::string& p, const char* key, bool required) {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      if (required) error(p, std::string("missing field \"") + key + "\"");
      return nullptr;
    }
    return &*it;
  }

  void unknown_fields(const json& obj, const std::string& p, std::initializer_list<std::string_view> allowed) {
    for (auto it = obj.begin(); it != obj.end(); ++it) {
      if (std::find(allowed.begin(), allowed.end(), it.key()) == allowed.end()) {
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        error(child(p, it.key()), "unknown field " + quote_text(it.key()) + " (known: " + list + ")");
      }
    }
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
        out[it.key()] = *f;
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

  std::string_view file_;
  const JsonPositionIndex& index_;
};

void Reader::read(const json& root, Performance& perf) {
  if (!is_object(root, "", "a meihua performance")) return;
  const json* format = member(root, "", "format", true);
  if (!format) return;
  const auto format_name = text(*format, "/format");
  if (!format_name) return;
  if (*format_name != kPerformanceFormat) {
    error("/format", "unknown format " + quote_text(*format_name) + " (expected \"" + std::string(kPerformanceFormat) + "\")");
    return;
  }
  const json* version = member(root, "", "version", true);
  if (!version) return;
  const auto v = integer(*version, "/version");
  if (!v) return;
  if (*v != kPerformanceVersion) {
    error("/version", "unsupported version " + std::to_string(*v) + " (this build reads version " +
                          std::to_string(kPerformanceVersion) + ")");
    return;
  }
  unknown_fields(root, "", {"format", "version", "name", "fps", "g", "poles", "start", "routine", "tracks", "jumps", "edits"});

  if (const json* name = member(root, "", "name", false)) {
    if (auto s = text(*name, "/name")) perf.name = *s;
  }
  if (const json* fps = member(root, "", "fps", false)) {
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
  if (const json* g = member(root, "", "g", false)) {
    if (auto f = number(*g, "/g")) {
      if (*f <= 0.0) {
        error("/g", "gravity g must be > 0 m/s², got " + format_number(*f));
      } else {
        perf.g = *f;
      }
    }
  }
  // Poles first: everything else refers to them.
  if (const json* poles = member(root, "", "poles", false)) read_poles(*poles, "/poles", perf);
  if (const json* start = member(root, "", "start", false)) read_start(*start, "/start", perf);
  if (const json* routine = member(root, "", "routine", false)) read_routine(*routine, "/routine", perf);
  if (const json* tracks = member(root, "", "tracks", false)) read_tracks(*tracks, "/tracks", perf);
  if (const json* jumps = member(root, "", "jumps", false)) read_jumps(*jumps, "/jumps", perf);
  if (const json* edits = member(root, "", "edits", false)) {
    read_key_edits(*edits, "/edits", perf, [this](const std::string& p, std::string m) { error(p, std::move(m)); });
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
    if (const json* id = member(item, pp, "id", true)) {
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
      if (const json* c = member(item, pp, axis, true)) {
        if (const auto f = real(*c, child(pp, axis))) (axis[0] == 'x' ? pole.ground.x : pole.ground.y) = *f;
      }
    }
    for (const char* size : {"height", "radius"}) {
      if (const json* c = member(item, pp, size, true)) {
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
  if (const json* l = member(v, p, "left_pole", false)) {
    if (auto id = pole_ref(*l, child(p, "left_pole"), perf)) perf.start_left_pole = *id;
  }
  if (const json* r = member(v, p, "right_pole", false)) {
    if (auto id = pole_ref(*r, child(p, "right_pole"), perf)) perf.start_right_pole = *id;
  }
  if (const json* y = member(v, p, "yaw_deg", false)) {
    if (auto a = degrees(*y, child(p, "yaw_deg"))) perf.start_yaw = *a;
  }
}

void Reader::read_routine(const json& v, const std::string& p, Performance& perf) {
  if (!is_array(v, p, "the routine")) return;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string pp = child(p, i);
    const json& item = v[i];
    if (!is_object(item, pp, "a routine item")) continue;
    unknown_fields(item, pp, {"kind", "name", "left_pole", "right_pole", "duration", "v0", "high_arc", "params"});
    RoutineItem r;
    if (const json* kind = member(item, pp, "kind", true)) {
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
    if (const json* name = member(item, pp, "name", true)) {
      if (auto s = text(*name, child(pp, "name"))) {
        if (s->empty()) {
          error(child(pp, "name"), "empty name");
        } else {
          r.name = *s;
        }
      }
    }
    if (const json* l = member(item, pp, "left_pole", false)) {
      if (auto id = pole_ref(*l, child(pp, "left_pole"), perf)) r.left_pole = *id;
    }
    if (const json* rp = member(item, pp, "right_pole", false)) {
      if (auto id = pole_ref(*rp, child(pp, "right_pole"), perf)) r.right_pole = *id;
    }
    if (const json* d = member(item, pp, "duration", false)) {
      if (auto f = number(*d, child(pp, "duration"))) {
        if (*f < 0.0) {
          error(child(pp, "duration"), "duration must be >= 0 s, got " + format_number(*f));
        } else {
          r.duration = *f;
        }
      }
    }
    if (const json* v0 = member(item, pp, "v0", false)) {
      if (auto f = real(*v0, child(pp, "v0"))) {
        if (*f <= 0.0f) {
          error(child(pp, "v0"), "jump speed v0 must be > 0 m/s, got " + format_number(*f));
        } else {
          r.jump.v0 = *f;
        }
      }
    }
    if (const json* h = member(item, pp, "high_arc", false)) {
      if (auto b = boolean(*h, child(pp, "high_arc"))) r.jump.high_arc = *b;
    }
    if (const json* prm = member(item, pp, "params", false)) {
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
    std::optional<double> previous;
    for (size_t i = 0; i < keys.size(); ++i) {
      const std::string kp = child(tp, i);
      if (!is_object(keys[i], kp, "a key")) continue;
      Key key;
      const size_t errors_before = errors.size();
      const bool time_ok = read_key(keys[i], kp, *id, perf, key);
      if (time_ok && previous && key.time < *previous) {
        error(child(kp, "t"), "time goes backwards (" + format_number(key.time) + " after " +
                                  format_number(*previous) + ")");
      } else if (time_ok && previous && key.time == *previous) {
        error(child(kp, "t"), "two keys at time " + format_number(key.time) +
                                  " (times must increase strictly along a track)");
      }
      if (time_ok) previous = key.time;
      if (errors.size() == errors_before) track.keys.push_back(std::move(key));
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
  if (const json* t = member(v, p, "t", true)) {
    if (auto f = number(*t, child(p, "t"))) {
      if (*f < 0.0) {
        error(child(p, "t"), "time must be >= 0 s, got " + format_number(*f));
      } else {
        key.time = *f;
        time_ok = true;
      }
    }
  }
  if (const json* poser = member(v, p, "poser", true)) {
    if (auto s = text(*poser, child(p, "poser"))) {
      if (auto ps = parse_poser(*s)) {
        key.poser = *ps;
      } else {
        error(child(p, "poser"), "unknown poser " + quote_text(*s) + " (known: PF1-PF3, PT1-PT3, PH1-PH4, manual)");
      }
    }
  }
  if (swivel) {
    if (const json* a = member(v, p, "swivel_deg", true)) {
      if (auto r = degrees(*a, child(p, "swivel_deg"))) key.position = glm::vec3(*r, 0.0f, 0.0f);
    }
  } else if (const json* pos = member(v, p, "position", true)) {
    if (auto xyz = vec3(*pos, child(p, "position"))) key.position = *xyz;
  }
  if (const json* y = member(v, p, "yaw_deg", false)) {
    if (auto a = degrees(*y, child(p, "yaw_deg"))) key.yaw = *a;
  }
  if (const json* interp = member(v, p, "interp", false)) {
    if (auto s = text(*interp, child(p, "interp"))) {
      if (auto in = parse_interp(*s)) {
        key.interp = *in;
      } else {
        error(child(p, "interp"), "unknown interp " + quote_text(*s) + " (known: bezier, hold, ballistic)");
      }
    }
  }
  if (const json* ease = member(v, p, "ease", false)) {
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
  if (const json* pole = member(v, p, "pole", false)) {
    if (auto id = pole_ref(*pole, child(p, "pole"), perf)) key.pole = *id;
  }
  if (const json* group = member(v, p, "group", false)) {
    if (auto n = integer(*group, child(p, "group"))) {
      if (*n < 0) {
        error(child(p, "group"), "group must be >= 0 (omit it for none), got " + std::to_string(*n));
      } else {
        key.group = *n;
      }
    }
  }
  if (const json* prm = member(v, p, "params", false)) {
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
    const size_t errors_before = errors.size();
    const char* names[4] = {"anticipate_start", "takeoff", "landing", "recover_end"};
    double* fields[4] = {&span.anticipate_start, &span.takeoff, &span.landing, &span.recover_end};
    for (int k = 0; k < 4; ++k) {
      if (const json* t = member(item, jp, names[k], true)) {
        if (auto f = number(*t, child(jp, names[k]))) {
          if (*f < 0.0) {
            error(child(jp, names[k]), "time must be >= 0 s, got " + format_number(*f));
          } else if (k > 0 && errors.size() == errors_before && *f < *fields[k - 1]) {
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
    if (const json* r = member(item, jp, "routine_index", false)) {
      if (auto n = integer(*r, child(jp, "routine_index"))) {
        if (*n < 0 || static_cast<size_t>(*n) >= perf.routine.size()) {
          error(child(jp, "routine_index"), "routine_index " + std::to_string(*n) + " is outside the routine (" +
                                                std::to_string(perf.routine.size()) + " items)");
        } else {
          span.routine_index = *n;
        }
      }
    }
    if (const json* f = member(item, jp, "from_pole", false)) {
      if (auto id = pole_ref(*f, child(jp, "from_pole"), perf)) span.from_pole = *id;
    }
    if (const json* t = member(item, jp, "to_pole", false)) {
      if (auto id = pole_ref(*t, child(jp, "to_pole"), perf)) span.to_pole = *id;
    }
    if (errors.size() == errors_before) {
      previous_start = span.anticipate_start;
      perf.timeline.jumps.push_back(span);
    }
  }
}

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

void write_string(std::string& out, std::string_view s) {
  out += '"';
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  out += '"';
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
void check_finite(const Performance& perf, std::vector<PerformanceError>& errors) {
  auto bad = [&](std::string pointer, std::string what) {
    PerformanceError e;
    e.file = "<memory>";
    e.pointer = std::move(pointer);
    e.message = std::move(what);
    errors.push_back(std::move(e));
  };
  auto fin = [](double v) { return std::isfinite(v); };
  if (!fin(perf.fps)) bad("/fps", "not a finite number");
  if (!fin(perf.g)) bad("/g", "not a finite number");
  if (!fin(perf.start_yaw)) bad("/start/yaw_deg", "not a finite number");
  for (size_t i = 0; i < perf.poles.size(); ++i) {
    const Pole& p = perf.poles[i];
    if (!fin(p.ground.x) || !fin(p.ground.y) || !fin(p.height) || !fin(p.radius)) {
      bad(child("/poles", i), "pole has a non-finite number");
    }
  }
  for (size_t i = 0; i < perf.routine.size(); ++i) {
    const RoutineItem& r = perf.routine[i];
    bool ok = fin(r.duration) && fin(r.jump.v0);
    for (const auto& [k, v] : r.params) ok = ok && fin(v);
    if (!ok) bad(child("/routine", i), "routine item has a non-finite number");
  }
  for (int t = 0; t < kTrackCount; ++t) {
    const Track& track = perf.timeline.tracks[static_cast<size_t>(t)];
    for (size_t i = 0; i < track.keys.size(); ++i) {
      const Key& k = track.keys[i];
      bool ok = fin(k.time) && fin(k.position.x) && fin(k.position.y) && fin(k.position.z) && fin(k.yaw) &&
                fin(k.ease.x1) && fin(k.ease.y1) && fin(k.ease.x2) && fin(k.ease.y2);
      for (const auto& [name, v] : k.params) ok = ok && fin(v);
      if (!ok) bad(child(child("/tracks", track_name(static_cast<TrackId>(t))), i), "key has a non-finite number");
    }
  }
  for (size_t i = 0; i < perf.timeline.jumps.size(); ++i) {
    const JumpSpan& j = perf.timeline.jumps[i];
    if (!fin(j.anticipate_start) || !fin(j.takeoff) || !fin(j.landing) || !fin(j.recover_end)) {
      bad(child("/jumps", i), "jump span has a non-finite time");
    }
  }
}

std::string errno_text(int e) { return std::strerror(e); }

}  // namespace

TextPosition JsonPositionIndex::find(std::string_view pointer) const {
  std::string p(pointer);
  while (true) {
    if (const auto it = positions.find(p); it != positions.end()) return it->second;
    if (p.empty()) return {};
    p.resize(p.rfind('/'));
  }
}

std::optional<JsonSyntaxError> build_json_position_index(std::string_view text, JsonPositionIndex& index) {
  index.positions.clear();
  return Indexer(text, index).run();
}

std::string PerformanceError::to_string() const {
  std::string out = file;
  if (position.line > 0) out += ":" + std::to_string(position.line) + ":" + std::to_string(position.col);
  out += ": ";
  if (position.line > 0 || !pointer.empty()) out += (pointer.empty() ? std::string("/") : pointer) + ": ";
  return out + message;
}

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

PerformanceLoadResult parse_performance(std::string_view text, std::string_view file_name) {
  PerformanceLoadResult result;
  auto whole_file_error = [&](std::string message) {
    result.errors.push_back({std::string(file_name), {}, "", std::move(message)});
    return result;
  };
  if (text.size() > kMaxPerformanceFileBytes) {
    return whole_file_error("the file is " + std::to_string(text.size() >> 20) + " MiB, more than the " +
                            std::to_string(kMaxPerformanceFileBytes >> 20) + " MiB a performance file may hold");
  }
  JsonPositionIndex index;
  if (auto syntax = build_json_position_index(text, index)) {
    result.errors.push_back({std::string(file_name), syntax->position, syntax->pointer, syntax->message});
    return result;
  }
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // The index accepts what nlohmann accepts except invalid UTF-8.
    result.errors.push_back({std::string(file_name), position_of_byte(text, e.byte > 0 ? e.byte - 1 : 0), "",
                             "invalid UTF-8 or malformed JSON"});
    return result;
  } catch (const std::exception& e) {
    return whole_file_error(std::string("cannot parse: ") + e.what());
  }
  Reader reader(file_name, index);
  Performance perf;
  try {
    reader.read(root, perf);
  } catch (const std::exception& e) {
    reader.error("", std::string("internal error while reading: ") + e.what());
  }
  std::stable_sort(reader.errors.begin(), reader.errors.end(), [](const PerformanceError& a, const PerformanceError& b) {
    return a.position.line != b.position.line ? a.position.line < b.position.line : a.position.col < b.position.col;
  });
  if (reader.errors.size() > kMaxReportedErrors) {
    const size_t more = reader.errors.size() - kMaxReportedErrors;
    reader.errors.resize(kMaxReportedErrors);
    reader.errors.push_back({std::string(file_name), {}, "", "... and " + std::to_string(more) + " more errors"});
  }
  result.errors = std::move(reader.errors);
  if (result.errors.empty()) result.performance = std::move(perf);
  return result;
}

PerformanceLoadResult load_performance(const std::string& path) {
  PerformanceLoadResult result;
  auto fail = [&](std::string message) {
    result.errors.push_back({path, {}, "", std::move(message)});
    return result;
  };
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return fail("cannot open: " + errno_text(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    const int e = errno;
    ::close(fd);
    return fail("cannot stat: " + errno_text(e));
  }
  if (S_ISDIR(st.st_mode)) {
    ::close(fd);
    return fail("is a directory, not a performance file");
  }
  if (static_cast<uint64_t>(st.st_size) > kMaxPerformanceFileBytes) {
    ::close(fd);
    return fail("the file is " + std::to_string(static_cast<uint64_t>(st.st_size) >> 20) + " MiB, more than the " +
                std::to_string(kMaxPerformanceFileBytes >> 20) + " MiB a performance file may hold");
  }
  std::string text;
  char buf[1 << 16];
  while (true) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int e = errno;
      ::close(fd);
      return fail("cannot read: " + errno_text(e));
    }
    if (n == 0) break;
    text.append(buf, static_cast<size_t>(n));
    if (text.size() > kMaxPerformanceFileBytes) {
      ::close(fd);
      return fail("the file is larger than the " + std::to_string(kMaxPerformanceFileBytes >> 20) + " MiB a performance file may hold");
    }
  }
  ::close(fd);
  return parse_performance(text, path);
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
    if (r.duration != 0.0) w.number("duration", r.duration);
    const bool jump = r.kind == RoutineItem::Kind::jump;
    if (jump || r.jump.v0 != default_item.jump.v0) w.real("v0", r.jump.v0);
    if (jump || r.jump.high_arc != default_item.jump.high_arc) w.boolean("high_arc", r.jump.high_arc);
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

std::vector<PerformanceError> check_performance(const Performance& performance) {
  std::vector<PerformanceError> errors;
  check_finite(performance, errors);
  if (!errors.empty()) return errors;
  PerformanceLoadResult r = parse_performance(performance_to_json(performance), "<memory>");
  return std::move(r.errors);
}

std::optional<std::string> save_performance(const Performance& performance, const std::string& path) {
  const std::vector<PerformanceError> problems = check_performance(performance);
  if (!problems.empty()) {
    return "not saving " + path + ": the performance is invalid: " + problems.front().to_string();
  }
  const std::string text = performance_to_json(performance);
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + tmp + ": " + errno_text(errno);
  auto abandon = [&](const std::string& what, int e) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return what + " " + tmp + ": " + errno_text(e);
  };
  size_t written = 0;
  while (written < text.size()) {
    const ssize_t n = ::write(fd, text.data() + written, text.size() - written);
    if (n < 0) {
      if (errno == EINTR) continue;
      return abandon("cannot write", errno);
    }
    written += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) return abandon("cannot fsync", errno);
  if (::close(fd) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot close " + tmp + ": " + errno_text(e);
  }
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = errno;
    ::unlink(tmp.c_str());
    return "cannot rename " + tmp + " over " + path + ": " + errno_text(e);
  }
  // Make the rename itself durable.
  const size_t slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
  const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) {
    ::fsync(dfd);
    ::close(dfd);
  }
  return std::nullopt;
}

}  // namespace meihua
