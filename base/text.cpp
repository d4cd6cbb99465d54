#include "base/text.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace vivfarm::text {
namespace {
bool is_space(char c) { return std::isspace(static_cast<unsigned char>(c)) != 0; }
}  // namespace

std::vector<NumberedLine> split_lines(std::string_view text) {
  std::vector<NumberedLine> lines;
  int number = 0;
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view row = text.substr(start, end - start);
    if (!row.empty() && row.back() == '\r') row.remove_suffix(1);
    lines.push_back({++number, std::string(row)});
    start = end + 1;
  }
  return lines;
}

std::vector<std::string> raw_fields(std::string_view row) {
  std::vector<std::string> fields;
  std::size_t i = 0;
  while (i < row.size()) {
    while (i < row.size() && is_space(row[i])) ++i;
    std::size_t j = i;
    while (j < row.size() && !is_space(row[j])) ++j;
    if (j > i) fields.emplace_back(row.substr(i, j - i));
    i = j;
  }
  return fields;
}

std::vector<std::string> data_fields(std::string_view row) {
  const std::size_t comment = row.find_first_of("!#%");
  return raw_fields(row.substr(0, comment));
}

bool is_blank(std::string_view row) { return std::all_of(row.begin(), row.end(), is_space); }

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && is_space(s[b])) ++b;
  while (e > b && is_space(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != std::toupper(static_cast<unsigned char>(b[i])))
      return false;
  }
  return true;
}

std::optional<double> parse_real(std::string_view token) {
  if (!token.empty() && token.front() == '+') {
    token.remove_prefix(1);
    if (!token.empty() && (token.front() == '+' || token.front() == '-')) return std::nullopt;
  }
  const std::size_t lead = !token.empty() && token.front() == '-' ? 1 : 0;
  if (lead >= token.size()) return std::nullopt;
  // from_chars also accepts "inf" and "nan"; a deck value must be a plain number.
  const char first = token[lead];
  if (!(std::isdigit(static_cast<unsigned char>(first)) || first == '.')) return std::nullopt;
  double value = 0;
  const auto [ptr, ec] =
      std::from_chars(token.data(), token.data() + token.size(), value, std::chars_format::general);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  if (!std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<int> parse_int(std::string_view token) {
  if (!token.empty() && token.front() == '+') token.remove_prefix(1);
  if (token.empty()) return std::nullopt;
  int value = 0;
  const auto [ptr, ec] = std::from_chars(token.data(), token.data() + token.size(), value);
  if (ec != std::errc() || ptr != token.data() + token.size()) return std::nullopt;
  return value;
}

std::string format_real(double value) {
  char buf[64];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, value);
  if (ec != std::errc()) return "nan";
  return std::string(buf, ptr);
}

std::string located(const std::string& file, int line, std::string_view message) {
  std::string out = file;
  if (line > 0) {
    out += ':';
    out += std::to_string(line);
  }
  out += ": ";
  out += message;
  return out;
}

Error located_error(const std::string& file, int line, std::string_view message) {
  return Error{located(file, line, message)};
}

Error expected_error(const std::string& file, int line, std::string_view what, std::string_view got) {
  std::string message = "expected ";
  message += what;
  message += ", got '";
  message += got;
  message += "'";
  return located_error(file, line, message);
}

}  // namespace vivfarm::text
