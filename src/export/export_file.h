// meihua export: writing an exported file so that no half-written file is ever left.
#pragma once

#include "core/error.h"

#include <optional>
#include <string>
#include <string_view>

namespace meihua {

// Writes `bytes` to `path` through a temporary file in the same folder that is synced and
// renamed over `path` (the core's atomic save). nullopt on success, else a one-line
// "cannot ...: reason" naming the path; on failure `path` is left as it was.
std::optional<Error> write_export_file(const std::string& path, std::string_view bytes);

}  // namespace meihua
