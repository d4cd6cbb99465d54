// CSV cells: RFC 4180 quoting and numbers that read back to the same double.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace vivfarm::results::csv {

// Quoted only when it must be: a comma, a quote, CR or LF inside.
std::string field(std::string_view text);
// Shortest text that parses back to `value`; "" for NaN or infinity.
std::string number(double value);
// One record, fields already formatted, ended by "\n".
void write_row(std::ostream& out, const std::vector<std::string>& fields);

}  // namespace vivfarm::results::csv
