// MoorDyn v2.7.1's fixed-width columns (docs/outputs.md): time right-aligned
// in 10 characters with 4 decimals, every other value right-aligned in 20
// characters in scientific notation with 7 digits after the point.
#pragma once

#include <string>
#include <string_view>

namespace vivfarm::output {

constexpr int kTimeWidth = 10;
constexpr int kValueWidth = 20;

void append_right(std::string& row, std::string_view text, int width);
void append_time(std::string& row, double t);       // "    0.0010"
void append_value(std::string& row, double value);  // "       8.5619862e-01"

// Full-precision CSV numbers: "%.10g" for time, "%.9e" for values.
void append_csv_time(std::string& row, double t);
void append_csv_value(std::string& row, double value);

}  // namespace vivfarm::output
