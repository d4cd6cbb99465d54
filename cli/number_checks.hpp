// Validators for numeric options: a finite number, with a message that says what was expected
// (CLI11's own range checks print the whole double range and let NaN through).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace vivfarm::cli {

// A finite number above `min` (strictly, or at least it); the text names what is expected.
inline CLI::Validator finite_number(double min, bool strict, const std::string& what) {
  return CLI::Validator(
      [min, strict, what](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0';
        if (!parsed || !std::isfinite(v) || (strict ? !(v > min) : !(v >= min)))
          return "expected " + what + ", got '" + text + "'";
        return {};
      },
      what);
}

inline CLI::Validator positive_number(const std::string& unit) {
  return finite_number(0, true, "a number > 0" + (unit.empty() ? "" : " (" + unit + ")"));
}

inline CLI::Validator non_negative_number(const std::string& unit) {
  return finite_number(0, false, "a number >= 0" + (unit.empty() ? "" : " (" + unit + ")"));
}

}  // namespace vivfarm::cli
