// meihua core: the performance file (docs/design.md §7), its loader, checker and atomic saver.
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

#include "core/error.h"
#include "core/io/json_document.h"
#include "core/performance.h"

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace meihua {

// JSON pointer (RFC 6901, e.g. "/tracks/left_foot/3/t"; "" is the root) -> where that
// value starts: the parsed document, which knows each value's position (one parse).
struct JsonPositionIndex {
  JsonDocument document;

  // The position of `pointer`, or of its nearest ancestor that exists.
  TextPosition find(std::string_view pointer) const;
};

// The limit on a whole file; the limits on JSON nesting and strings are in json_document.h.
constexpr size_t kMaxPerformanceFileBytes = 64u << 20;  // 64 MiB
// The longest performance: every time in the file (key times, jump phases, routine
// durations) lies in [0, kMaxPerformanceSeconds], so frame counts and indices stay far
// inside 32 bits even at the highest rate (86400 s x 1000 fps = 8.64e7 frames).
constexpr double kMaxPerformanceSeconds = 86400.0;  // 24 h

// Parse `text` into `index` (cleared first). Returns the first syntax error, or nullopt
// when `text` is one valid JSON value (with optional surrounding whitespace) nested at
// most kMaxJsonDepth deep with no string longer than kMaxJsonStringBytes and no
// duplicate object key.
std::optional<JsonSyntaxError> build_json_position_index(std::string_view text, JsonPositionIndex& index);

// The core's Error (pointer, message) located in a file.
struct PerformanceError : Error {
  std::string file;        // as given to the loader
  TextPosition position;   // 0:0 for whole-file errors (cannot open, too large)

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
// `text` (optional): receives the text read, for checks that need it again (a file is read
// once: a second read could find another file, or a FIFO, in its place).
PerformanceLoadResult load_performance(const std::string& path, std::string* text = nullptr);

// The canonical file text of `performance` (ends with a newline). Non-finite numbers
// are written as 0; check_performance() tells beforehand whether there are any.
std::string performance_to_json(const Performance& performance);

// The checks parse_performance applies, on an in-memory performance (no positions; the
// pointer says where the value would be in the file). Empty when it would load.
std::vector<PerformanceError> check_performance(const Performance& performance);

// Write `performance` to `path` safely (write_file_atomically in core/io/file_io.h): a
// temporary created exclusively under a unique name in the same folder, with the old
// file's mode, fsync'ed, then renamed over `path` (over the final target when `path` is
// a symlink, which stays a link). On any failure the old file is left untouched, the
// temporary is removed and the returned message says what failed and where (e.g.
// "cannot create a temporary file in /x for perf.json: Not a directory"). A performance that
// check_performance() rejects is not written. nullopt on success.
std::optional<Error> save_performance(const Performance& performance, const std::string& path);

// Shortest decimal text that reads back (as the same type) to exactly `value`:
// std::to_chars shortest round-trip. "0" for both zeros; non-finite values give "0".
std::string format_number(double value);
std::string format_number(float value);

}  // namespace meihua
