// CSV exports of a study (`vivfarm export pareto|results`). RFC 4180 quoting;
// numbers in shortest round-trip form. Columns: docs/storage.md, "Export".
#pragma once

#include <cstdint>
#include <ostream>
#include <string>

#include "base/expected.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::results {

enum class ExportKind {
  pareto,   // front members, ascending case id (a robust study: design id)
  results,  // every case with an outcome (done or failed), ascending case id (a robust study: every design)
  cases,    // every case with an outcome, one row per run (design, scenario)
};

// With deck_fields, a column per deck field the cases set (fixed, variable, derived and mass
// matching targets, named by their path, in the order the first case sets them) follows the
// design variables: what each case's deck was given, such as the derived BA.
struct ExportOptions {
  bool deck_fields = false;
};

// Writes the export of `snapshot` to `out`; returns the data rows written.
std::int64_t write_export_csv(const storage::StudySnapshot& snapshot, ExportKind kind, std::ostream& out,
                              const ExportOptions& options = {});

// Reads the study at `db_path` read-only (works while a coordinator writes) and
// writes the CSV to `csv_path` through a temporary file renamed into place, so
// a reader of `csv_path` never sees half an export. Returns the data rows written.
Expected<std::int64_t> export_csv_file(const std::string& db_path, ExportKind kind,
                                       const std::string& csv_path, const ExportOptions& options = {});

}  // namespace vivfarm::results
