#include "core/error.h"

#include <charconv>
#include <string_view>

namespace meihua {

int Error::routine_index() const {
  constexpr std::string_view kPrefix = "/routine/";
  const std::string_view p = pointer;
  if (p.substr(0, kPrefix.size()) != kPrefix) return -1;
  const char* first = p.data() + kPrefix.size();
  const char* last = p.data() + p.size();
  int index = -1;
  const auto [end, ec] = std::from_chars(first, last, index);
  if (ec != std::errc() || end == first || (end != last && *end != '/') || index < 0) return -1;
  return index;
}

std::string Error::to_string() const { return pointer.empty() ? message : pointer + ": " + message; }

std::string message_of(const std::optional<Error>& e) { return e ? e->message : std::string(); }

Error routine_error(int index, std::string message) {
  return index < 0 ? Error(std::move(message)) : Error("/routine/" + std::to_string(index), std::move(message));
}

}  // namespace meihua
