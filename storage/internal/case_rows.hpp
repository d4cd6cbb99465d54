// Internal to storage/: a case's row and a result's row as read from the file, shared by the
// whole-study reads (study_db_reads.cpp) and the page reads (study_db_pages.cpp).
#pragma once

#include <string>

#include "base/expected.hpp"
#include "storage/internal/sqlite_connection.hpp"
#include "storage/study_records.hpp"

namespace vivfarm::storage::rows {

// "SELECT <a case's columns> FROM cases" at a schema version; read_case reads its row.
std::string case_select(int version);
Expected<CaseRecord> read_case(const std::string& path, const sqlite::Statement& row);

// A stored design names exactly the study's variables (the baseline, none).
Status check_design(const std::string& path, const study::StudyDefinition& d, const CaseRecord& c);

// A result's row from its first column on: case_id, e_viv, e_drag, the P2P (p2p1, p2p2, p2p3
// in version 1; p2p_json from version 2), steps, dt_s, scheme, wall_s, worker, recorded_ms.
Expected<CaseResult> read_result(const std::string& path, const sqlite::Statement& row, int version);
// How many columns read_result reads at a schema version.
inline int result_columns(int version) { return version == 1 ? 12 : 10; }

}  // namespace vivfarm::storage::rows
