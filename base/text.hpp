// Text primitives shared by every reader of input files (decks, currents, specs): line splitting,
// strict number parsing, and the "FILE:LINE: expected X, got 'Y'" messages.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::text {

// One physical line of an input file; number is 1-based.
struct NumberedLine {
  int number = 0;
  std::string text;  // without the line terminator (\n or \r\n)
};

std::vector<NumberedLine> split_lines(std::string_view text);

// Whitespace-separated fields. MoorDyn v2 treats '!', '#' and '%' as the
// start of a comment in data rows, so everything from the first of them on
// is dropped.
std::vector<std::string> data_fields(std::string_view row);
// Whitespace-separated fields, nothing treated as a comment.
std::vector<std::string> raw_fields(std::string_view row);

bool is_blank(std::string_view row);
std::string trim(std::string_view s);
std::string upper(std::string_view s);
bool iequals(std::string_view a, std::string_view b);

// Strict: the whole token must be a finite decimal number ("9e6", "-1", "+.5").
std::optional<double> parse_real(std::string_view token);
// Strict: the whole token must be a decimal integer that fits an int.
std::optional<int> parse_int(std::string_view token);

// Shortest text that reads back to exactly the same double.
std::string format_real(double value);

// "file:line: expected <what>, got '<got>'"
Error expected_error(const std::string& file, int line, std::string_view what, std::string_view got);
// "file:line: <message>"
Error located_error(const std::string& file, int line, std::string_view message);
std::string located(const std::string& file, int line, std::string_view message);

}  // namespace vivfarm::text
