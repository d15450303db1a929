// meihua app: the performance a command works on - the file it names, or the built-in
// demo when it names none.
#pragma once

#include "core/performance.h"

#include <optional>
#include <string>

namespace meihua::app {

// The performance in `file` (every located error printed to stderr, one a line, and
// nullopt when it does not load), or the demo performance for "". `text` (optional): the
// file's text, as read (empty for the demo).
std::optional<Performance> load_performance_or_demo(const std::string& file, std::string* text = nullptr);

}  // namespace meihua::app
