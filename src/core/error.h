// meihua core: the one error type of the core. A function that can fail returns
// std::optional<Error>, empty on success (or, when it also produces a value, fills an
// out-parameter and returns the same). The pointer says where in the performance
// document the fault lies, so the CLI can print it and the editor can select it.
#pragma once

#include <optional>
#include <string>
#include <utility>

namespace meihua {

struct Error {
  std::string pointer;  // JSON pointer ("/routine/4", "/poles/2/height"); "" = the document as a whole, or none
  std::string message;  // one line: what is wrong (and what to do)

  Error() = default;
  // An error about the document as a whole (no pointer): `return "fps must be > 0";`.
  Error(std::string what) : message(std::move(what)) {}  // NOLINT(google-explicit-constructor)
  Error(const char* what) : message(what) {}             // NOLINT(google-explicit-constructor)
  Error(std::string at, std::string what) : pointer(std::move(at)), message(std::move(what)) {}

  // The routine item the pointer lies in ("/routine/4/v0" -> 4), or -1.
  int routine_index() const;
  // "/routine/4: message", or the message alone without a pointer.
  std::string to_string() const;
};

// The message of `e`, or "" when there is none (for results that may hold an error).
std::string message_of(const std::optional<Error>& e);

// An error about routine item `index` (pointer "/routine/<index>"; none when index < 0).
Error routine_error(int index, std::string message);

}  // namespace meihua
