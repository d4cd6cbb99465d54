// Validators for numeric options: a finite number, with a message that says what was expected
// (CLI11's own range checks print the whole double range and let NaN through).
#pragma once

#include <CLI/CLI.hpp>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace vivfarm::cli {

// `text` whole as a finite decimal number, or nothing: strtod alone would also take a
// leading blank, hex ("0x1p-3") and "inf".
inline std::optional<double> finite_value(const std::string& text) {
  if (text.find_first_not_of("0123456789+-.eE") != std::string::npos) return std::nullopt;
  const char* begin = text.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A finite number above `min` (strictly, or at least it) and at most `max`; the text names
// what is expected.
inline CLI::Validator finite_number(double min, bool strict, const std::string& what, double max = HUGE_VAL) {
  return CLI::Validator(
      [min, strict, what, max](std::string& text) -> std::string {
        const std::optional<double> v = finite_value(text);
        if (!v || (strict ? !(*v > min) : !(*v >= min)) || *v > max)
          return "expected " + what + ", got '" + text + "'";
        return {};
      },
      what);
}

// A whole number from `min` to `max`, in decimal digits (an optional sign, no point or
// exponent), read exactly: "08" is 8. The text is rewritten in plain digits, because CLI11's
// own integer conversion reads "010" as octal 8 and "0x10" as hex. Give it with
// ->transform(), which keeps the rewrite (->check() discards it).
inline CLI::Validator whole_number(long long min, long long max, const std::string& what) {
  return CLI::Validator(
      [min, max, what](std::string& text) -> std::string {
        const std::string bad = "expected " + what + ", got '" + text + "'";
        const std::size_t digits = text.empty() || (text[0] != '+' && text[0] != '-') ? 0 : 1;
        if (text.size() == digits || text.find_first_not_of("0123456789", digits) != std::string::npos)
          return bad;
        long long v = 0;
        const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
        const auto [end, ec] = std::from_chars(begin, text.data() + text.size(), v);
        if (ec != std::errc() || end != text.data() + text.size() || v < min || v > max) return bad;
        text = std::to_string(v);
        return {};
      },
      what);
}

// A stored case's id (n_designs is at most 1e6).
inline CLI::Validator case_id_number() {
  return whole_number(0, std::numeric_limits<long long>::max(), "a case id >= 0");
}

inline CLI::Validator positive_number(const std::string& unit) {
  return finite_number(0, true, "a number > 0" + (unit.empty() ? "" : " (" + unit + ")"));
}

inline CLI::Validator non_negative_number(const std::string& unit) {
  return finite_number(0, false, "a number >= 0" + (unit.empty() ? "" : " (" + unit + ")"));
}

// "a,b,c" as finite numbers, every item given: CLI11's own split drops empty items, so that
// "-5,,-19" silently became two. An error text, or empty when `out` holds the numbers.
inline std::string split_numbers(const std::string& text, std::vector<double>& out) {
  out.clear();
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = text.find(',', begin);
    const std::string item = text.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
    const std::optional<double> v = finite_value(item);
    if (!v) return "expected comma-separated finite numbers, got '" + item + "' in '" + text + "'";
    out.push_back(*v);
    if (end == std::string::npos) return {};
    begin = end + 1;
  }
}

// A case's wall-time limit: 0 (none), or 1 ms (a worker's clock step) up to 1e9 s (31 years;
// a lease in ms stays exact). Below 1 ms the worker raised it to 1 ms without a word.
inline CLI::Validator wall_limit_number() {
  const std::string what = "a number of seconds: 0 (no limit), or from 0.001 to 1e9";
  return CLI::Validator(
      [what](std::string& text) -> std::string {
        const std::optional<double> v = finite_value(text);
        if (!v || !(*v == 0 || (*v >= 1e-3 && *v <= 1e9))) return "expected " + what + ", got '" + text + "'";
        return {};
      },
      what);
}

}  // namespace vivfarm::cli
