// Validators for numeric options: a finite number, with a message that says what was expected
// (CLI11's own range checks print the whole double range and let NaN through).
#pragma once

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <string>

namespace vivfarm::cli {

// A finite number above `min` (strictly, or at least it) and at most `max`; the text names
// what is expected.
inline CLI::Validator finite_number(double min, bool strict, const std::string& what,
                                    double max = HUGE_VAL) {
  return CLI::Validator(
      [min, strict, what, max](std::string& text) -> std::string {
        const char* begin = text.c_str();
        char* end = nullptr;
        const double v = std::strtod(begin, &end);
        const bool parsed = end != begin && *end == '\0';
        if (!parsed || !std::isfinite(v) || (strict ? !(v > min) : !(v >= min)) || v > max)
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

// A case's wall-time limit: 0 (none) up to 1e9 s (31 years; a lease in ms stays exact).
inline CLI::Validator wall_limit_number() {
  return finite_number(0, false, "a number of seconds from 0 (no limit) to 1e9", 1e9);
}

}  // namespace vivfarm::cli
