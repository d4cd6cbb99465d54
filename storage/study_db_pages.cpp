// Reading a study a page at a time: for a reader that must hold only what it works on (the
// coordinator of a study of a million cases; `vivfarm run` checking a stored study). Every
// page is one read on an index, so its cost does not grow with the study: cases_by_state
// holds (state, id), the row id being the last column of every SQLite index, cases are
// keyed by id and results by case id.
#include <algorithm>
#include <limits>
#include <optional>

#include "storage/internal/case_rows.hpp"
#include "storage/internal/study_db_impl.hpp"

namespace vivfarm::storage {
namespace {

std::int64_t limit_of(std::size_t limit) {
  return static_cast<std::int64_t>(
      std::min<std::size_t>(limit, static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max())));
}

// The cases a prepared case_select returns, each design checked against the definition.
Expected<std::vector<CaseRecord>> checked_cases(sqlite::Statement& stmt, const std::string& path,
                                                const study::StudyDefinition& definition) {
  std::vector<CaseRecord> out;
  for (;;) {
    auto rc = stmt.step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    auto c = rows::read_case(path, stmt);
    if (!c) return c.error();
    if (auto st = rows::check_design(path, definition, *c); !st) return st.error();
    out.push_back(std::move(*c));
  }
  return out;
}

}  // namespace

Expected<std::vector<CaseRecord>> StudyDb::load_cases_page(CaseState state, std::int64_t after_id,
                                                           std::size_t limit,
                                                           const study::StudyDefinition& definition) {
  auto stmt = impl_->connection.prepare(rows::case_select(impl_->schema_version) +
                                        " WHERE state = ?1 AND id > ?2 ORDER BY id LIMIT ?3");
  if (!stmt) return stmt.error();
  stmt->bind(1, std::string_view(to_string(state)));
  stmt->bind(2, after_id);
  stmt->bind(3, limit_of(limit));
  return checked_cases(*stmt, impl_->path, definition);
}

Expected<std::vector<CaseRecord>> StudyDb::load_all_cases_page(std::int64_t after_id, std::size_t limit,
                                                               const study::StudyDefinition& definition) {
  auto stmt = impl_->connection.prepare(rows::case_select(impl_->schema_version) +
                                        " WHERE id > ?1 ORDER BY id LIMIT ?2");
  if (!stmt) return stmt.error();
  stmt->bind(1, after_id);
  stmt->bind(2, limit_of(limit));
  return checked_cases(*stmt, impl_->path, definition);
}

Expected<std::vector<std::int64_t>> StudyDb::load_case_ids_page(CaseState state, std::int64_t after_id,
                                                                std::size_t limit) {
  auto stmt =
      impl_->connection.prepare("SELECT id FROM cases WHERE state = ?1 AND id > ?2 ORDER BY id LIMIT ?3");
  if (!stmt) return stmt.error();
  stmt->bind(1, std::string_view(to_string(state)));
  stmt->bind(2, after_id);
  stmt->bind(3, limit_of(limit));
  std::vector<std::int64_t> out;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    out.push_back(stmt->column_int64(0));
  }
  return out;
}

Expected<std::vector<StoredResult>> StudyDb::load_results_page(std::int64_t after_case_id,
                                                               std::size_t limit) {
  const int version = impl_->schema_version;
  auto stmt = impl_->connection.prepare(
      std::string("SELECT r.case_id, r.e_viv, r.e_drag, ") +
      (version == 1 ? "r.p2p1, r.p2p2, r.p2p3" : "r.p2p_json") +
      ", r.steps, r.dt_s, r.scheme, r.wall_s, r.worker, r.recorded_ms, c.is_baseline"
      " FROM results r JOIN cases c ON c.id = r.case_id WHERE r.case_id > ?1 ORDER BY r.case_id LIMIT ?2");
  if (!stmt) return stmt.error();
  stmt->bind(1, after_case_id);
  stmt->bind(2, limit_of(limit));
  std::vector<StoredResult> out;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    auto r = rows::read_result(impl_->path, *stmt, version);
    if (!r) return r.error();
    out.push_back({std::move(*r), stmt->column_int64(rows::result_columns(version)) != 0});
  }
  return out;
}

Expected<std::optional<CaseRecord>> StudyDb::find_case(std::int64_t case_id) {
  auto stmt = impl_->connection.prepare(rows::case_select(impl_->schema_version) + " WHERE id = ?1");
  if (!stmt) return stmt.error();
  stmt->bind(1, case_id);
  auto rc = stmt->step();
  if (!rc) return rc.error();
  if (*rc != SQLITE_ROW) return std::optional<CaseRecord>{};
  auto c = rows::read_case(impl_->path, *stmt);
  if (!c) return c.error();
  return std::optional<CaseRecord>(std::move(*c));
}

}  // namespace vivfarm::storage
