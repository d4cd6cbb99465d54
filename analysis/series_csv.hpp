// Numeric columns of a CSV time series: a header row of names, then one row of numbers
// per sample, comma-separated (the metric series `vivfarm simulate --out` writes,
// docs/outputs.md, or any such table). Quoted fields are not read.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::analysis {

struct SeriesColumns {
  std::vector<double> time;                 // the time column, as written
  std::vector<std::string> names;           // the value columns, in the order asked for
  std::vector<std::vector<double>> values;  // values[c][row]: column names[c], row by row
  std::vector<int> lines;                   // each row's line in the file (1-based), for messages
};

// Errors name the file and line: unreadable or empty file, no value column asked for, a
// named column missing (the message lists the header's names), a row with another number
// of fields than the header, a cell that is not a finite number. Blank lines are skipped.
Expected<SeriesColumns> read_series_csv(const std::filesystem::path& file, const std::string& time_column,
                                        const std::vector<std::string>& value_columns);

// The rows with from <= time <= to. Errors: from >= to, or fewer than `min_rows` rows in
// the window (the message gives the series' time range).
Expected<SeriesColumns> window_of(const SeriesColumns& series, double from, double to, std::size_t min_rows);

}  // namespace vivfarm::analysis
