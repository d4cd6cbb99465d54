// The tests' CSV reader (tests/common/csv_table.hpp) under the farm tests' names.
#pragma once

#include "tests/common/csv_table.hpp"

namespace vivfarm::farm_test {
using test_csv::cell_number;
using test_csv::CsvTable;
using test_csv::parse_csv_records;
using test_csv::read_csv;
}  // namespace vivfarm::farm_test
