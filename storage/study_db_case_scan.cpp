// Reading every case of a study a page at a time, whatever its state: for a reader that
// checks the whole study without holding it (`vivfarm run` resuming a study of 10^6 cases).
// Each page is one range on the primary key.
#include <algorithm>
#include <limits>

#include "storage/internal/case_rows.hpp"
#include "storage/internal/study_db_impl.hpp"

namespace vivfarm::storage {

Expected<std::vector<CaseRecord>> StudyDb::load_all_cases_page(std::int64_t after_id, std::size_t limit,
                                                               const study::StudyDefinition& definition) {
  auto stmt = impl_->connection.prepare(rows::case_select(impl_->schema_version) +
                                        " WHERE id > ?1 ORDER BY id LIMIT ?2");
  if (!stmt) return stmt.error();
  stmt->bind(1, after_id);
  stmt->bind(2, static_cast<std::int64_t>(std::min<std::size_t>(
                    limit, static_cast<std::size_t>(std::numeric_limits<std::int64_t>::max()))));
  std::vector<CaseRecord> out;
  for (;;) {
    auto rc = stmt->step();
    if (!rc) return rc.error();
    if (*rc != SQLITE_ROW) break;
    auto c = rows::read_case(impl_->path, *stmt);
    if (!c) return c.error();
    if (auto st = rows::check_design(impl_->path, definition, *c); !st) return st.error();
    out.push_back(std::move(*c));
  }
  return out;
}

}  // namespace vivfarm::storage
