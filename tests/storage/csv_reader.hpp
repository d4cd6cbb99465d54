// The tests' CSV reader (tests/common/csv_table.hpp) under the storage tests' names.
#pragma once

#include <string>

#include "tests/common/csv_table.hpp"

namespace vivfarm::storage::testing {
using test_csv::CsvTable;
using test_csv::parse_csv;
inline std::string read_text(const std::string& path) { return test_csv::read_text(path); }
}  // namespace vivfarm::storage::testing
