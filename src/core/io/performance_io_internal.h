// meihua core: helpers shared by the performance file's reader, writer and checker
// (performance_read.cpp, performance_write.cpp, performance_io.cpp). Not a public API.
#pragma once

#include "core/io/json_document.h"

#include <cmath>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

namespace meihua::perf_io {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
constexpr double kMaxFps = 1000.0;

// ---- JSON pointers (RFC 6901) --------------------------------------------------------

inline std::string child(const std::string& pointer, std::string_view token) {
  std::string out = pointer;
  append_pointer_token(out, token);
  return out;
}

inline std::string child(const std::string& pointer, size_t index) { return child(pointer, std::to_string(index)); }

// ---- reading: what every reader of a part of the file shares ---------------------------
// `error(pointer, message)` reports a located error (each reader keeps its own list).

// A name from the file as an error message shows it: quoted, control bytes as '?', at
// most 64 bytes ("..." after).
std::string quote_text(std::string_view s);

// A finite number at `p`, or nullopt after reporting what is there instead.
template <class Error>
std::optional<double> read_number(const JsonValue& v, const std::string& p, Error&& error) {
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

// Reports each member of the object `obj` (at `p`) whose name is not in `allowed`.
template <class Error>
void check_known_fields(const JsonValue& obj, const std::string& p, std::initializer_list<std::string_view> allowed,
                        Error&& error) {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    bool known = false;
    for (std::string_view a : allowed) known = known || a == it.key();
    if (known) continue;
    std::string list;
    for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
    std::string message = "unknown field " + quote_text(it.key()) + " (known: " + list + ")";
    // The member's position is at hand: a reporter that takes it is spared looking the
    // pointer up again (a search through the object for each of its unknown members).
    if constexpr (std::is_invocable_v<Error&, std::string, std::string, TextPosition>) {
      error(child(p, it.key()), std::move(message), it.value().position());
    } else {
      error(child(p, it.key()), std::move(message));
    }
  }
}

// ---- writing ---------------------------------------------------------------------------

// Appends `s` as a JSON string literal (quotes, escapes; control bytes as \n, \t, \r or \u00XX).
void write_string(std::string& out, std::string_view s);

}  // namespace meihua::perf_io
