// meihua app: range checks for command-line values, shared by the cmd_*.cpp files.
//
// CLI11 converts "nan", "inf" and 1e39 to doubles without complaint and its Range check
// lets NaN through (every comparison with NaN is false), so numeric options use
// finite_in() instead: the value must parse completely, be finite and lie in the range.
// A failed check is a CLI11 ValidationError, which main() prints as one line, exit 2.
#pragma once

#include "app/command.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

namespace meihua::app {

// "0.001" for 1e-3, "1e+06" for 1e6: short, exact enough for a message.
inline std::string short_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Parses all of `text` as a finite decimal double ("120", "-1.5", "2e3"; an optional
// leading '+'). Not hexadecimal ("0x78"), not "inf"/"nan", no spaces: strtod would take
// "0x78" for 120.
inline std::optional<double> parse_finite(std::string_view text) {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  if (text.empty() || text.front() == '+') return std::nullopt;
  double v = 0.0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v == 0.0 ? 0.0 : v;  // -0 is 0
}

// A finite number in [lo, hi] (or (lo, hi] with open_low). `unit` ends the message.
inline CLI::Validator finite_in(double lo, double hi, const std::string& unit, bool open_low = false) {
  const std::string range = std::string(open_low ? "(" : "[") + short_number(lo) + ", " + short_number(hi) + "]";
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        const auto v = parse_finite(s);
        if (!v || (open_low ? !(*v > lo) : !(*v >= lo)) || !(*v <= hi)) {
          return "'" + s + "' is not a number in " + range + (unit.empty() ? "" : " " + unit);
        }
        if (*v == 0.0) s = "0";  // "-0" is stored and printed as 0
        return {};
      },
      "NUMBER in " + range);
}

// A comma-separated list of `n` finite numbers each with |x| <= limit.
inline CLI::Validator finite_list(int n, double limit, const std::string& what) {
  return CLI::Validator(
      [=](std::string& s) -> std::string {
        std::string_view rest = s;
        for (int i = 0; i < n; ++i) {
          const size_t comma = rest.find(',');
          if ((comma == std::string_view::npos) != (i == n - 1)) {
            return "'" + s + "' is not " + what;
          }
          const auto v = parse_finite(rest.substr(0, comma));
          if (!v || std::fabs(*v) > limit) {
            return "'" + s + "' is not " + what + " (each a finite number, |x| <= " + short_number(limit) + ")";
          }
          if (comma != std::string_view::npos) rest = rest.substr(comma + 1);
        }
        return {};
      },
      what);
}

// A non-empty string (a file or folder name given as "" is a mistake, never "none").
inline CLI::Validator non_empty(const std::string& what) {
  return CLI::Validator(
      [=](std::string& s) -> std::string { return s.empty() ? what + " must not be empty" : std::string(); },
      what);
}

// Parses all of `text` as a decimal integer in [lo, hi].
inline std::optional<int64_t> parse_int(std::string_view text, int64_t lo, int64_t hi) {
  int64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi) return std::nullopt;
  return v;
}

}  // namespace meihua::app
