// The cases of a study as its database holds them, for a coordinator that pages them in
// (CaseBook::page_from) instead of reading the whole study: how the study stands when it
// opens, pages of pending cases in id order, and one case's standing. Reads through the
// writer's own connection, between its commits; one thread, the coordinator's.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "base/expected.hpp"
#include "coordinator/case_book.hpp"
#include "storage/study_db.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::coordinator {

// How the scheduler takes a case the database holds (a stored lease is voided by CaseBook).
CaseStanding standing_of(const storage::CaseRecord& record);

class StoredCases final : public CaseStore {
 public:
  // Every case read whole (a stored lease, a page of pending cases) is shown to `on_load`
  // first: the coordinator's catalog takes what it will send of it.
  using OnLoad = std::function<void(const storage::CaseRecord&)>;

  // `db` outlives this. `definition` is the study's: a stored design is checked against it.
  StoredCases(storage::StudyDb& db, study::StudyDefinition definition, OnLoad on_load = {});

  // How the study stands: the counts (one COUNT query), the final cases' ids (a page of ids
  // at a time) and the cases stored leased, read whole. Read it before the leases are voided.
  Expected<StoredStudy> read_study();

  Expected<std::vector<StoredCase>> pending_after(std::int64_t after, std::size_t limit) override;
  Expected<std::optional<CaseStanding>> standing(std::int64_t case_id) override;

 private:
  storage::StudyDb& db_;
  study::StudyDefinition definition_;
  OnLoad on_load_;
};

}  // namespace vivfarm::coordinator
