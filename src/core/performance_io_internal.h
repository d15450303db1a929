// meihua core: helpers shared by the performance file's reader, writer and checker
// (performance_read.cpp, performance_write.cpp, performance_io.cpp). Not a public API.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace meihua::perf_io {

constexpr double kDegPerRad = 180.0 / 3.14159265358979323846;
constexpr double kRadPerDeg = 3.14159265358979323846 / 180.0;
constexpr double kMaxFps = 1000.0;

// ---- JSON pointers (RFC 6901) --------------------------------------------------------

inline void append_pointer_token(std::string& pointer, std::string_view token) {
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

inline std::string child(const std::string& pointer, std::string_view token) {
  std::string out = pointer;
  append_pointer_token(out, token);
  return out;
}

inline std::string child(const std::string& pointer, size_t index) { return child(pointer, std::to_string(index)); }

}  // namespace meihua::perf_io
