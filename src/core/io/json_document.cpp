#include "core/io/json_document.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <iterator>
#include <unordered_map>
#include <unordered_set>

namespace meihua {
namespace {

using Type = JsonValue::Type;

struct Range {
  uint32_t first;  // index into children; for a flat container, of its first child node
  uint32_t count;  // elements, or members (an object's children are key, value pairs)
};
struct StringRef {
  uint32_t offset;  // into the arena
  uint32_t size;
};
union Payload {
  double d;
  int64_t i;
  uint64_t u;
  bool b;
  Range range;
  StringRef str;
};
// 12 bytes a value (4-byte aligned, the payload's double read unaligned where it must):
// a long array of short numbers costs 6 times its text in nodes, not 8.
constexpr uint32_t kMaxTextBytes = uint32_t{1} << 28;  // what the offset's 28 bits hold
#pragma pack(push, 4)
struct Node {
  uint32_t offset : 28;  // byte offset of the value's first character in the text
  Type type : 3;
  // A container whose children are all scalars (keys included): they are the nodes right
  // after it, in order, so no list of their indices is kept (a long array of numbers costs
  // its nodes alone).
  bool flat : 1;
  Payload p;
};
#pragma pack(pop)
static_assert(sizeof(Node) == 12, "a value is 12 bytes");

// A vector in fixed chunks: growing never copies, so memory stays at what is used.
template <typename T>
class Chunked {
 public:
  static constexpr size_t kShift = 12;
  static constexpr size_t kChunk = size_t{1} << kShift;

  void push_back(const T& v) {
    if ((size_ >> kShift) == chunks_.size()) chunks_.push_back(std::make_unique_for_overwrite<T[]>(kChunk));
    chunks_[size_ >> kShift][size_ & (kChunk - 1)] = v;
    ++size_;
  }
  T& operator[](size_t i) { return chunks_[i >> kShift][i & (kChunk - 1)]; }
  const T& operator[](size_t i) const { return chunks_[i >> kShift][i & (kChunk - 1)]; }
  size_t size() const { return size_; }
  void clear() {
    chunks_.clear();
    size_ = 0;
  }
  size_t memory_bytes() const { return chunks_.size() * kChunk * sizeof(T) + chunks_.capacity() * sizeof(void*); }

 private:
  std::vector<std::unique_ptr<T[]>> chunks_;
  size_t size_ = 0;
};

std::string describe(char c) {
  if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) {
    char buf[8];
    std::snprintf(buf, sizeof buf, "0x%02x", static_cast<unsigned char>(c));
    return std::string("byte ") + buf;
  }
  return std::string("'") + c + "'";
}

bool is_structural(char c) { return c == '{' || c == '}' || c == '[' || c == ']' || c == ',' || c == ':'; }
bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

// Where the lexer is: the offset of the last character it read. The lexer reads every
// character once, in order, through the iterator, and has read at most one character
// beyond the token of each SAX event, so the event's token is found by looking back from
// here (the Builder does, only as far as the token's own length).
struct Tracker {
  const char* base = nullptr;
  uint32_t pos = 0;
};

class TrackingIterator {
 public:
  using iterator_category = std::input_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackingIterator(const char* p, Tracker* t) : p_(p), t_(t) {}
  const char& operator*() const {
    t_->pos = static_cast<uint32_t>(p_ - t_->base);
    return *p_;
  }
  TrackingIterator& operator++() {
    ++p_;
    return *this;
  }
  TrackingIterator operator++(int) {
    TrackingIterator old = *this;
    ++p_;
    return old;
  }
  bool operator==(const TrackingIterator& o) const { return p_ == o.p_; }
  bool operator!=(const TrackingIterator& o) const { return p_ != o.p_; }

 private:
  const char* p_;
  Tracker* t_;
};

}  // namespace

struct JsonDocument::Storage {
  Chunked<Node> nodes;
  Chunked<uint32_t> children;
  std::string arena;
  std::vector<uint32_t> line_starts{0};
};

namespace {

using json = nlohmann::json;

// The SAX handler: builds the nodes, checks our limits, words the syntax errors.
class Builder {
 public:
  Builder(std::string_view text, JsonDocument::Storage& s, Tracker& t) : text_(text), s_(s), t_(t) {}

  std::optional<JsonSyntaxError> error;

  bool null() { return scalar(Type::null, Payload{.u = 0}, word_start()); }
  bool boolean(bool v) { return scalar(Type::boolean, Payload{.b = v}, word_start()); }
  bool number_integer(int64_t v) { return number(Type::integer, Payload{.i = v}); }
  bool number_unsigned(uint64_t v) { return number(Type::unsigned_integer, Payload{.u = v}); }
  bool number_float(double v, const std::string&) { return number(Type::real, Payload{.d = v}); }
  bool string(std::string& v) {
    if (!short_enough(v, true)) return false;
    return scalar(Type::string, Payload{.str = store(v, false)}, string_start());
  }
  bool binary(json::binary_t&) { return fail(t_.pos, child_pointer(), "binary values are not JSON"); }

  bool start_object(std::size_t) { return open(Type::object); }
  bool start_array(std::size_t) { return open(Type::array); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(std::string& k) {
    Frame& f = frames_.back();
    if (!short_enough(k, false)) return false;
    // Duplicate keys: a linear look at small objects, a set for large ones.
    auto key_of_member = [&](uint32_t i) {
      const uint32_t node = f.flat ? f.node + 1 + 2 * i : pending_[f.pending_start + 2 * i];
      const StringRef r = s_.nodes[node].p.str;
      return std::string_view(s_.arena).substr(r.offset, r.size);
    };
    if (f.count < 16) {
      for (uint32_t i = 0; i < f.count; ++i) {
        if (key_of_member(i) == k) return duplicate(k);
      }
    } else {
      if (!f.keys) {
        f.keys = std::make_unique<std::unordered_set<std::string>>();
        for (uint32_t i = 0; i < f.count; ++i) f.keys->emplace(key_of_member(i));
      }
      if (!f.keys->insert(k).second) return duplicate(k);
    }
    Node n{string_start(), Type::string, false, Payload{.str = store(k, true)}};
    if (!f.flat) pending_.push_back(static_cast<uint32_t>(s_.nodes.size()));
    s_.nodes.push_back(n);
    f.last_key = static_cast<uint32_t>(s_.nodes.size() - 1);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const nlohmann::detail::exception& ex) {
    if (error) return false;
    const std::string what = ex.what();
    if (ex.id == 406) {  // number overflow
      const std::string token = number_text(word_start());
      const std::string shown = token.size() > 24 ? token.substr(0, 24) + "..." : token;
      return fail(word_start(), child_pointer(), "number " + shown + " is not finite (too large for a double)");
    }
    // "... syntax error while parsing CONTEXT - DETAIL[; last read: '...'][; expected ...]"
    std::string context, detail;
    if (const size_t at = what.find("while parsing "); at != std::string::npos) {
      const size_t dash = what.find(" - ", at);
      context = what.substr(at + 14, dash == std::string::npos ? std::string::npos : dash - at - 14);
      if (dash != std::string::npos) detail = what.substr(dash + 3);
    }
    const uint32_t end = static_cast<uint32_t>(std::min(text_.size(), position));
    const uint32_t last = end > 0 ? end - 1 : 0;  // the character the lexer stopped at
    const bool eof = position > text_.size() || detail.find("end of input;") != std::string::npos;
    const bool value_context = context == "value";
    const std::string where = value_context ? child_pointer() : container_pointer();

    if (detail.rfind("unexpected ", 0) == 0) {
      if (value_context && detail.find("; expected end of input") != std::string::npos) {
        return fail(token_start_before(end), "", "unexpected text after the end of the JSON document");
      }
      if (eof) {
        const uint32_t at = static_cast<uint32_t>(text_.size());
        if (value_context) return fail(at, where, "unexpected end of file: expected a value");
        if (context == "object key") return fail(at, where, "unexpected end of file inside an object");
        if (context == "object separator") return fail(at, where, separator_message());
        if (context == "array") return fail(at, where, "unexpected end of file inside an array: expected ',' or ']'");
        return fail(at, where, "unexpected end of file inside an object: expected ',' or '}'");
      }
      const uint32_t at = token_start_before(end);
      const std::string got = "unexpected " + describe(text_[at]);
      if (value_context) return fail(at, where, got + ": expected a value");
      if (context == "object key") return fail(at, where, got + ": expected a \"key\" string");
      if (context == "object separator") return fail(at, where, separator_message());
      if (context == "array") return fail(at, where, got + ": expected ',' or ']' after an array element");
      return fail(at, where, got + ": expected ',' or '}' after an object member");
    }
    // The lexer refused a token.
    auto has = [&](const char* s) { return detail.find(s) != std::string::npos; };
    if (has("invalid string")) {
      if (has("missing closing quote")) {
        return fail(opening_quote_before(static_cast<uint32_t>(text_.size())), where, "unterminated string");
      }
      if (position > text_.size()) {
        return fail(static_cast<uint32_t>(text_.size()), where,
                    has("'\\u'") ? "unterminated \\u escape" : "unterminated string");
      }
      if (has("control character")) {
        return fail(last, where,
                    text_[last] == '\n' ? "unterminated string (newline inside a string)" : "control character in a string");
      }
      if (has("ill-formed UTF-8")) {
        // The lexer stops at the byte that broke the sequence; name the sequence's lead
        // byte when that one is an ASCII character or a new lead after a cut-off sequence.
        uint32_t at = last;
        const auto byte = [&](uint32_t i) { return static_cast<unsigned char>(text_[i]); };
        if (byte(at) < 0x80 || byte(at) >= 0xC0) {
          uint32_t k = at;
          while (k > 0 && (byte(k - 1) & 0xC0) == 0x80) --k;
          if (k > 0 && byte(k - 1) >= 0xC0 && at - (k - 1) < 4) at = k - 1;
        }
        return fail(at, where, "invalid UTF-8 in a string (" + describe(text_[at]) + ")");
      }
      if (has("forbidden character after backslash")) {
        return fail(last > 0 ? last - 1 : 0, where, "invalid escape \\" + std::string(1, text_[last]) + " in a string");
      }
      if (has("'\\u'")) return fail(last, where, "invalid \\u escape: expected 4 hex digits");
      if (has("surrogate")) return fail(last, where, "unpaired UTF-16 surrogate in \\u escape");
      return fail(last, where, "invalid string");
    }
    if (has("invalid number")) {
      const uint32_t at = position > text_.size() ? static_cast<uint32_t>(text_.size()) : last;
      if (has("after '-'")) return fail(at, where, "invalid number: expected a digit");
      if (has("after '.'")) return fail(at, where, "invalid number: expected a digit after '.'");
      return fail(at, where, "invalid number: expected a digit in the exponent");
    }
    if (has("invalid literal")) {
      // A number run into letters ("1x") is a number and then an unexpected character.
      const uint32_t w = word_start();
      const char c = w < text_.size() ? text_[w] : '\0';
      if (c == '-' || (c >= '0' && c <= '9')) {
        const uint32_t after = w + static_cast<uint32_t>(number_text(w).size());
        const std::string got = "unexpected " + describe(after < text_.size() ? text_[after] : ' ');
        if (frames_.empty()) return fail(after, "", "unexpected text after the end of the JSON document");
        if (frames_.back().type == Type::array) {
          return fail(after, container_pointer(), got + ": expected ',' or ']' after an array element");
        }
        return fail(after, container_pointer(), got + ": expected ',' or '}' after an object member");
      }
      if (c == 't') return fail(w, where, "invalid literal (expected 'true')");
      if (c == 'f') return fail(w, where, "invalid literal (expected 'false')");
      if (c == 'n') return fail(w, where, "invalid literal (expected 'null')");
      return fail(w, where, "unexpected " + describe(c) + ": expected a value");
    }
    return fail(last, where, "malformed JSON (" + detail + ")");
  }

 private:
  struct Frame {
    uint32_t node;
    uint32_t pending_start;
    uint32_t count = 0;  // elements or members so far
    Type type;
    uint32_t token = 0;                 // where it sits in its parent: an index or a key node
    uint32_t last_key = UINT32_MAX;     // node of the last key read (objects)
    bool flat = true;                   // no child is a container (yet): see Node::flat
    std::unique_ptr<std::unordered_set<std::string>> keys;  // objects with many members
  };

  bool fail(uint32_t offset, std::string pointer, std::string message) {
    if (!error) {
      JsonSyntaxError e;
      e.position = position(offset);
      e.pointer = std::move(pointer);
      e.message = std::move(message);
      error = std::move(e);
    }
    return false;
  }

  TextPosition position(uint32_t offset) const {
    int line = 1;
    size_t line_start = 0;
    for (size_t i = 0; i < offset && i < text_.size(); ++i) {
      if (text_[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    return {line, static_cast<int>(offset - line_start) + 1};
  }

  static bool is_word(char c) { return !is_space(c) && !is_structural(c) && c != '"'; }

  // The opening quote of the string whose text runs up to `end` (exclusive): the last
  // quote before it that is not escaped (preceded by an even number of backslashes).
  uint32_t opening_quote_before(uint32_t end) const {
    for (uint32_t i = end; i-- > 0;) {
      if (text_[i] != '"') continue;
      uint32_t slashes = 0;
      while (slashes < i && text_[i - 1 - slashes] == '\\') ++slashes;
      if (slashes % 2 == 0) return i;
    }
    return 0;
  }

  // The first character of the run of word characters (a number or a literal) that ends
  // at or before `at`.
  uint32_t word_start_before(uint32_t at) const {
    if (text_.empty()) return 0;
    uint32_t i = std::min<uint32_t>(at, static_cast<uint32_t>(text_.size() - 1));
    while (i > 0 && !is_word(text_[i])) --i;
    while (i > 0 && is_word(text_[i - 1])) --i;
    return i;
  }

  // At a string or key event the lexer has just read the closing quote.
  uint32_t string_start() const { return opening_quote_before(t_.pos); }
  // At a number or literal event the lexer is on its last character or one beyond.
  uint32_t word_start() const { return word_start_before(t_.pos); }

  // The start of the token that ends at `end` (exclusive).
  uint32_t token_start_before(uint32_t end) const {
    if (end == 0) return 0;
    const char c = text_[end - 1];
    if (is_structural(c)) return end - 1;
    if (c == '"') return opening_quote_before(end - 1);
    return word_start_before(end - 1);
  }

  std::string number_text(uint32_t at) const {
    size_t e = at;
    while (e < text_.size() && (text_[e] == '-' || text_[e] == '+' || text_[e] == '.' || text_[e] == 'e' ||
                                text_[e] == 'E' || (text_[e] >= '0' && text_[e] <= '9'))) {
      ++e;
    }
    return std::string(text_.substr(at, e - at));
  }

  std::string separator_message() const {
    return "expected ':' after the key \"" + (frames_.empty() ? std::string() : key_text(frames_.back().last_key)) + "\"";
  }

  // The pointer of the value about to be read in the innermost container.
  std::string child_pointer() const {
    std::string p = container_pointer();
    if (frames_.empty()) return p;
    const Frame& f = frames_.back();
    append_pointer_token(p, f.type == Type::array ? std::to_string(f.count) : key_text(f.last_key));
    return p;
  }

  // The pointer of the innermost open container, built only when an error needs it.
  std::string container_pointer() const {
    std::string p;
    for (size_t i = 1; i < frames_.size(); ++i) {
      const Frame& parent = frames_[i - 1];
      append_pointer_token(p, parent.type == Type::array ? std::to_string(frames_[i].token) : key_text(frames_[i].token));
    }
    return p;
  }

  std::string key_text(uint32_t node) const {
    if (node == UINT32_MAX) return {};
    const StringRef r = s_.nodes[node].p.str;
    return std::string(std::string_view(s_.arena).substr(r.offset, r.size));
  }

  // A number, refused when written with a leading zero (nlohmann reads "01" as 0, 1).
  bool number(Type type, Payload p) {
    const uint32_t start = word_start();
    size_t d = start;
    if (d < text_.size() && text_[d] == '-') ++d;
    if (d + 1 < text_.size() && text_[d] == '0' && text_[d + 1] >= '0' && text_[d + 1] <= '9') {
      return fail(start, child_pointer(), "invalid number: leading zero");
    }
    return scalar(type, p, start);
  }

  bool short_enough(const std::string& s, bool value) {
    if (s.size() <= kMaxJsonStringBytes) return true;
    return fail(string_start(), value ? child_pointer() : container_pointer(),
                "string longer than " + std::to_string(kMaxJsonStringBytes) + " bytes");
  }

  bool duplicate(const std::string& k) {
    return fail(string_start(), container_pointer(), "duplicate key \"" + k + "\"");
  }

  StringRef store(const std::string& s, bool intern) {
    if (intern && interned_.size() < 4096) {
      const auto [it, added] = interned_.try_emplace(s, StringRef{static_cast<uint32_t>(s_.arena.size()),
                                                                  static_cast<uint32_t>(s.size())});
      if (added) s_.arena += s;
      return it->second;
    }
    const StringRef r{static_cast<uint32_t>(s_.arena.size()), static_cast<uint32_t>(s.size())};
    s_.arena += s;
    return r;
  }

  void add(const Node& n) {
    if (!frames_.empty()) {
      Frame& f = frames_.back();
      if (f.flat && (n.type == Type::array || n.type == Type::object)) {
        // The first child that is a container: from here on the children are listed.
        for (uint32_t i = f.node + 1; i < s_.nodes.size(); ++i) pending_.push_back(i);
        f.flat = false;
      }
      if (!f.flat) pending_.push_back(static_cast<uint32_t>(s_.nodes.size()));
      ++f.count;
    }
    s_.nodes.push_back(n);
  }

  bool scalar(Type type, Payload p, uint32_t offset) {
    add(Node{offset, type, false, p});
    return true;
  }

  bool open(Type type) {
    if (frames_.size() >= static_cast<size_t>(kMaxJsonDepth)) {
      return fail(t_.pos, child_pointer(),
                  "nesting deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    }
    uint32_t token = 0;
    if (!frames_.empty()) token = frames_.back().type == Type::array ? frames_.back().count : frames_.back().last_key;
    const uint32_t index = static_cast<uint32_t>(s_.nodes.size());
    add(Node{t_.pos, type, false, Payload{.range = {0, 0}}});
    Frame f;
    f.node = index;
    f.pending_start = static_cast<uint32_t>(pending_.size());
    f.type = type;
    f.token = token;
    frames_.push_back(std::move(f));
    return true;
  }

  bool close() {
    Frame& f = frames_.back();
    Node& n = s_.nodes[f.node];
    n.p.range.count = f.count;
    n.flat = f.flat;
    if (f.flat) {
      n.p.range.first = f.node + 1;
    } else {
      n.p.range.first = static_cast<uint32_t>(s_.children.size());
      for (size_t i = f.pending_start; i < pending_.size(); ++i) s_.children.push_back(pending_[i]);
      pending_.resize(f.pending_start);
      if (pending_.empty() && pending_.capacity() > 4096) pending_ = {};  // a long list, no longer needed
    }
    frames_.pop_back();
    return true;
  }

  std::string_view text_;
  JsonDocument::Storage& s_;
  Tracker& t_;
  std::vector<Frame> frames_;
  std::vector<uint32_t> pending_;  // children of the open containers, innermost last
  std::unordered_map<std::string, StringRef> interned_;
};

}  // namespace

// ---- JsonValue -------------------------------------------------------------------

namespace {
const Node& node_of(const JsonDocument::Storage& s, uint32_t i) { return s.nodes[i]; }
}  // namespace

JsonValue::Type JsonValue::type() const { return node_of(*doc_->s_, node_).type; }

const char* JsonValue::type_name() const {
  switch (type()) {
    case Type::null: return "null";
    case Type::boolean: return "boolean";
    case Type::integer:
    case Type::unsigned_integer:
    case Type::real: return "number";
    case Type::string: return "string";
    case Type::array: return "array";
    case Type::object: return "object";
  }
  return "null";
}

template <>
double JsonValue::get<double>() const {
  const Node& n = node_of(*doc_->s_, node_);
  switch (n.type) {
    case Type::integer: return static_cast<double>(n.p.i);
    case Type::unsigned_integer: return static_cast<double>(n.p.u);
    case Type::real: return n.p.d;
    default: return 0.0;
  }
}
template <>
int64_t JsonValue::get<int64_t>() const {
  const Node& n = node_of(*doc_->s_, node_);
  switch (n.type) {
    case Type::integer: return n.p.i;
    case Type::unsigned_integer: return static_cast<int64_t>(n.p.u);
    case Type::real: return static_cast<int64_t>(n.p.d);
    default: return 0;
  }
}
template <>
uint64_t JsonValue::get<uint64_t>() const {
  const Node& n = node_of(*doc_->s_, node_);
  switch (n.type) {
    case Type::integer: return static_cast<uint64_t>(n.p.i);
    case Type::unsigned_integer: return n.p.u;
    case Type::real: return static_cast<uint64_t>(n.p.d);
    default: return 0;
  }
}
template <>
bool JsonValue::get<bool>() const {
  const Node& n = node_of(*doc_->s_, node_);
  return n.type == Type::boolean && n.p.b;
}
std::string_view JsonValue::string_view() const {
  const Node& n = node_of(*doc_->s_, node_);
  if (n.type != Type::string) return {};
  return std::string_view(doc_->s_->arena).substr(n.p.str.offset, n.p.str.size);
}
template <>
std::string JsonValue::get<std::string>() const {
  return std::string(string_view());
}

size_t JsonValue::size() const {
  const Node& n = node_of(*doc_->s_, node_);
  return n.type == Type::array || n.type == Type::object ? n.p.range.count : 0;
}

JsonValue JsonValue::operator[](size_t i) const {
  const Node& n = node_of(*doc_->s_, node_);
  const size_t slot = n.type == Type::object ? n.p.range.first + 2 * i + 1 : n.p.range.first + i;
  return JsonValue(doc_, n.flat ? static_cast<uint32_t>(slot) : doc_->s_->children[slot]);
}

std::string_view JsonValue::key_at(size_t i) const {
  const Node& n = node_of(*doc_->s_, node_);
  const size_t slot = n.p.range.first + 2 * i;
  return JsonValue(doc_, n.flat ? static_cast<uint32_t>(slot) : doc_->s_->children[slot]).string_view();
}

std::optional<JsonValue> JsonValue::find(std::string_view key) const {
  if (!is_object()) return std::nullopt;
  const size_t count = size();
  for (size_t i = 0; i < count; ++i) {
    if (key_at(i) == key) return (*this)[i];
  }
  return std::nullopt;
}

uint32_t JsonValue::offset() const { return node_of(*doc_->s_, node_).offset; }
TextPosition JsonValue::position() const { return doc_->position_of_offset(offset()); }

// ---- JsonDocument ----------------------------------------------------------------

JsonDocument::JsonDocument() : s_(std::make_unique<Storage>()) {}
JsonDocument::~JsonDocument() = default;
JsonDocument::JsonDocument(JsonDocument&&) noexcept = default;
JsonDocument& JsonDocument::operator=(JsonDocument&&) noexcept = default;

bool JsonDocument::empty() const { return s_->nodes.size() == 0; }

TextPosition JsonDocument::position_of_offset(uint32_t offset) const {
  const auto it = std::upper_bound(s_->line_starts.begin(), s_->line_starts.end(), offset);
  const size_t line = static_cast<size_t>(it - s_->line_starts.begin());
  return {static_cast<int>(line), static_cast<int>(offset - s_->line_starts[line - 1]) + 1};
}

TextPosition JsonDocument::find(std::string_view pointer) const {
  if (empty()) return {};
  JsonValue v = root();
  size_t pos = 0;
  while (pos < pointer.size() && pointer[pos] == '/') {
    const size_t next = std::min(pointer.find('/', pos + 1), pointer.size());
    std::string token;
    for (size_t i = pos + 1; i < next; ++i) {
      if (pointer[i] == '~' && i + 1 < next && (pointer[i + 1] == '0' || pointer[i + 1] == '1')) {
        token += pointer[i + 1] == '0' ? '~' : '/';
        ++i;
      } else {
        token += pointer[i];
      }
    }
    if (v.is_object()) {
      const auto m = v.find(token);
      if (!m) break;
      v = *m;
    } else if (v.is_array()) {
      size_t index = 0;
      const auto r = std::from_chars(token.data(), token.data() + token.size(), index);
      if (token.empty() || r.ec != std::errc() || r.ptr != token.data() + token.size() || index >= v.size()) break;
      v = v[index];
    } else {
      break;
    }
    pos = next;
  }
  return v.position();
}

size_t JsonDocument::memory_bytes() const {
  return s_->nodes.memory_bytes() + s_->children.memory_bytes() + s_->arena.capacity() +
         s_->line_starts.capacity() * sizeof(uint32_t);
}

std::optional<JsonSyntaxError> parse_json_document(std::string_view text, JsonDocument& doc) {
  doc.s_ = std::make_unique<JsonDocument::Storage>();
  JsonDocument::Storage& s = *doc.s_;
  auto failed = [&](JsonSyntaxError e) {
    doc.s_ = std::make_unique<JsonDocument::Storage>();
    return std::optional<JsonSyntaxError>(std::move(e));
  };
  if (text.size() >= 3 && text.substr(0, 3) == "\xEF\xBB\xBF") {
    return failed({{"", "the file starts with a byte-order mark; save it as UTF-8 without BOM"}, {1, 1}});
  }
  if (text.size() >= kMaxTextBytes) return failed({{"", "the text is 256 MiB or more"}, {}});
  Tracker t;
  t.base = text.data();
  Builder b(text, s, t);
  const TrackingIterator first(text.data(), &t);
  const TrackingIterator last(text.data() + text.size(), &t);
  bool ok = false;
  try {
    ok = json::sax_parse(first, last, &b, json::input_format_t::json, true, false);
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    return failed({{"", std::string("malformed JSON: ") + e.what()}, {1, 1}});
  }
  if (b.error) return failed(std::move(*b.error));
  if (!ok) return failed({{"", "malformed JSON"}, {1, 1}});
  for (const char* p = text.data(), *end = text.data() + text.size();
       (p = static_cast<const char*>(std::memchr(p, '\n', static_cast<size_t>(end - p)))) != nullptr; ++p) {
    s.line_starts.push_back(static_cast<uint32_t>(p - text.data()) + 1);
  }
  return std::nullopt;
}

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

}  // namespace meihua
