#include "solver/output/fixed_width.hpp"

#include <array>
#include <charconv>

namespace vivfarm::output {
namespace {

// std::to_chars writes what printf's %.Nf / %.Ne write (two-digit exponents,
// "nan", "inf") without the locale and format-string parsing.
std::string_view format(std::array<char, 64>& buf, double v, std::chars_format fmt, int precision) {
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v, fmt, precision);
  return {buf.data(), static_cast<std::size_t>(res.ptr - buf.data())};
}

}  // namespace

void append_right(std::string& row, std::string_view text, int width) {
  if (static_cast<int>(text.size()) < width) row.append(static_cast<std::size_t>(width) - text.size(), ' ');
  row.append(text);
}

void append_time(std::string& row, double t) {
  std::array<char, 64> buf;
  append_right(row, format(buf, t, std::chars_format::fixed, 4), kTimeWidth);
}

void append_value(std::string& row, double value) {
  std::array<char, 64> buf;
  append_right(row, format(buf, value, std::chars_format::scientific, 7), kValueWidth);
}

void append_csv_time(std::string& row, double t) {
  std::array<char, 64> buf;
  row.append(format(buf, t, std::chars_format::general, 10));
}

void append_csv_value(std::string& row, double value) {
  std::array<char, 64> buf;
  row.append(format(buf, value, std::chars_format::scientific, 9));
}

}  // namespace vivfarm::output
