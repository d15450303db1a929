// meihua core: the performance file (SPEC §7), its loader, checker and atomic saver.
// The format is documented field by field in docs/performance_format.md.
//
// Text: UTF-8 JSON. Units in the file: seconds, metres, m/s, m/s²; angles in degrees
// only where the field name says so (`yaw_deg`, `swivel_deg`); radians in memory.
// Canonical form: save writes a fixed key order, fixed indentation and the shortest
// decimal that reads back to the same float/double, so load -> save is byte-stable for
// any file save wrote, and load -> save -> load gives an identical Performance.
//
// Errors: every problem is reported as `file:line:col: /json/pointer: what is wrong`,
// line and col 1-based (col counts bytes) at the offending value. Loading never throws.
#pragma once

#include "core/performance.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace meihua {

// Where a JSON value starts in the text.
struct TextPosition {
  int line = 0;  // 1-based; 0 = unknown (the error is about the whole file)
  int col = 0;   // 1-based byte column
};

// JSON pointer (RFC 6901, e.g. "/tracks/left_foot/3/t"; "" is the root) -> where that
// value starts. Built by one tokenizer pass that also checks the JSON syntax, so a
// syntax error is reported at its line:col before anything else reads the text.
struct JsonPositionIndex {
  std::unordered_map<std::string, TextPosition> positions;

  // The position of `pointer`, or of its nearest ancestor that is known.
  TextPosition find(std::string_view pointer) const;
};

// Syntax error from building the index.
struct JsonSyntaxError {
  TextPosition position;
  std::string pointer;  // the value being read when it failed ("" = the root)
  std::string message;  // e.g. "expected ',' or ']' after an array element"
};

// Limits that keep hostile input from costing unbounded time or memory.
constexpr int kMaxJsonDepth = 64;                         // nesting of arrays/objects
constexpr size_t kMaxPerformanceFileBytes = 64u << 20;    // 64 MiB
constexpr size_t kMaxJsonStringBytes = 4096;              // any one string (names, keys)

// Tokenize `text`, filling `index` (cleared first). Returns the first syntax error, or
// nullopt when `text` is one valid JSON value (with optional surrounding whitespace)
// nested at most kMaxJsonDepth deep with no string longer than kMaxJsonStringBytes and
// no duplicate object key.
std::optional<JsonSyntaxError> build_json_position_index(std::string_view text, JsonPositionIndex& index);

struct PerformanceError {
  std::string file;        // as given to the loader
  TextPosition position;   // 0:0 for whole-file errors (cannot open, too large)
  std::string pointer;     // JSON pointer of the offending value ("" = root)
  std::string message;     // what is wrong, one line

  // "file:line:col: /pointer: message" (or "file: message" without a position).
  std::string to_string() const;
};

struct PerformanceLoadResult {
  std::optional<Performance> performance;  // set only when errors is empty
  std::vector<PerformanceError> errors;    // in file order; at most kMaxReportedErrors
  bool ok() const { return errors.empty() && performance.has_value(); }
};
constexpr size_t kMaxReportedErrors = 20;

// Parse and check a performance document. `file_name` only labels the errors.
PerformanceLoadResult parse_performance(std::string_view text, std::string_view file_name = "<text>");
// Read `path` and parse it. A file that cannot be read is one error without a position.
PerformanceLoadResult load_performance(const std::string& path);

// The canonical file text of `performance` (ends with a newline). Non-finite numbers
// are written as 0; check_performance() tells beforehand whether there are any.
std::string performance_to_json(const Performance& performance);

// The checks parse_performance applies, on an in-memory performance (no positions; the
// pointer says where the value would be in the file). Empty when it would load.
std::vector<PerformanceError> check_performance(const Performance& performance);

// Write `performance` to `path` atomically: the text goes to `path + ".tmp"` in the same
// folder, is fsync'ed, then renamed over `path`. On any failure the old file is left
// untouched, the temporary is removed and the returned message says what failed and
// where (e.g. "cannot create /x/perf.json.tmp: Not a directory"). A performance that
// check_performance() rejects is not written. nullopt on success.
std::optional<std::string> save_performance(const Performance& performance, const std::string& path);

// Shortest decimal text that reads back (as the same type) to exactly `value`:
// std::to_chars shortest round-trip. "0" for both zeros; non-finite values give "0".
std::string format_number(double value);
std::string format_number(float value);

}  // namespace meihua
