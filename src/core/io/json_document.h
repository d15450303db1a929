// meihua core: a JSON document that knows where each of its values starts in the text.
//
// parse_json_document() runs nlohmann-json's SAX parser once over the text and builds a
// compact read-only tree (16 bytes a value, strings in one arena, object keys interned)
// while a position-tracking input iterator notes where every token starts, so each value
// carries its byte offset and line:col comes from a table of line starts. Syntax errors
// are reported at their line:col with the JSON pointer of the value being read and a
// message in our own words ("expected ',' or ']' after an array element").
//
// Besides JSON syntax (RFC 8259, UTF-8 checked) the parser refuses: a byte-order mark,
// numbers no double holds (1e999), numbers with a leading zero, nesting deeper than
// kMaxJsonDepth, strings longer than kMaxJsonStringBytes and duplicate object keys.
#pragma once

#include "core/error.h"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace meihua {

// Where a JSON value starts in the text.
struct TextPosition {
  int line = 0;  // 1-based; 0 = unknown (the error is about the whole file)
  int col = 0;   // 1-based byte column
};

// Limits that keep hostile input from costing unbounded time or memory.
constexpr int kMaxJsonDepth = 64;            // nesting of arrays/objects
constexpr size_t kMaxJsonStringBytes = 4096;  // any one string (names, keys)

// Appends "/" and `token` to a JSON pointer (RFC 6901: '~' as "~0", '/' as "~1").
void append_pointer_token(std::string& pointer, std::string_view token);

// Syntax error from parsing.
// Where the text stops being JSON: the pointer of the value being read ("" = the root),
// the message ("expected ',' or ']' after an array element") and the line and column.
struct JsonSyntaxError : Error {
  TextPosition position;
};

class JsonDocument;

// A value of a JsonDocument (a view: valid while the document lives). The accessors are
// named after nlohmann::json's, so code reads the same over either.
class JsonValue {
 public:
  enum class Type : uint8_t { null, boolean, integer, unsigned_integer, real, string, array, object };

  JsonValue(const JsonDocument* doc, uint32_t node) : doc_(doc), node_(node) {}

  Type type() const;
  bool is_null() const { return type() == Type::null; }
  bool is_boolean() const { return type() == Type::boolean; }
  bool is_number() const { return type() == Type::integer || type() == Type::unsigned_integer || type() == Type::real; }
  // Written without a fraction or exponent (as nlohmann::json: both signed and unsigned).
  bool is_number_integer() const { return type() == Type::integer || type() == Type::unsigned_integer; }
  bool is_number_unsigned() const { return type() == Type::unsigned_integer; }
  bool is_number_float() const { return type() == Type::real; }
  bool is_string() const { return type() == Type::string; }
  bool is_array() const { return type() == Type::array; }
  bool is_object() const { return type() == Type::object; }
  // "null", "boolean", "number", "string", "array", "object".
  const char* type_name() const;

  // Scalars; a number converts to any of the arithmetic types.
  template <typename T>
  T get() const;
  std::string_view string_view() const;

  // Arrays and objects: the number of elements or members (0 for scalars).
  size_t size() const;
  // Element `i` of an array, or the value of member `i` of an object.
  JsonValue operator[](size_t i) const;
  // Key of member `i` of an object.
  std::string_view key_at(size_t i) const;
  // The member named `key` (objects only), or nullopt.
  std::optional<JsonValue> find(std::string_view key) const;

  // Where the value starts in the text.
  TextPosition position() const;
  uint32_t offset() const;

  // Iterating the members of an object (or elements of an array: key() is empty).
  class iterator {
   public:
    iterator(const JsonValue* parent, size_t i) : parent_(parent), i_(i) {}
    std::string_view key() const { return parent_->is_object() ? parent_->key_at(i_) : std::string_view(); }
    JsonValue value() const { return (*parent_)[i_]; }
    JsonValue operator*() const { return value(); }
    iterator& operator++() {
      ++i_;
      return *this;
    }
    bool operator!=(const iterator& o) const { return i_ != o.i_; }
    bool operator==(const iterator& o) const { return i_ == o.i_; }

   private:
    const JsonValue* parent_;
    size_t i_;
  };
  iterator begin() const { return iterator(this, 0); }
  iterator end() const { return iterator(this, size()); }

 private:
  friend class JsonDocument;
  const JsonDocument* doc_;
  uint32_t node_;
};

class JsonDocument {
 public:
  JsonDocument();
  ~JsonDocument();
  JsonDocument(JsonDocument&&) noexcept;
  JsonDocument& operator=(JsonDocument&&) noexcept;

  // The root value (null for an empty document).
  JsonValue root() const { return JsonValue(this, 0); }
  bool empty() const;

  // The position of the value at `pointer` (RFC 6901), or of its nearest ancestor that
  // exists; {0, 0} for an empty document.
  TextPosition find(std::string_view pointer) const;
  TextPosition position_of_offset(uint32_t offset) const;

  // Bytes held (for the memory benchmark).
  size_t memory_bytes() const;

  struct Storage;

 private:
  friend class JsonValue;
  friend std::optional<JsonSyntaxError> parse_json_document(std::string_view text, JsonDocument& doc);
  std::unique_ptr<Storage> s_;
};

// Parses `text` into `doc` (cleared first). nullopt when `text` is one valid JSON value
// (with optional surrounding whitespace) within the limits above; else the first error,
// and `doc` holds nothing.
std::optional<JsonSyntaxError> parse_json_document(std::string_view text, JsonDocument& doc);

template <>
double JsonValue::get<double>() const;
template <>
int64_t JsonValue::get<int64_t>() const;
template <>
uint64_t JsonValue::get<uint64_t>() const;
template <>
bool JsonValue::get<bool>() const;
template <>
std::string JsonValue::get<std::string>() const;

}  // namespace meihua
