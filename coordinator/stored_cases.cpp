#include "coordinator/stored_cases.hpp"

#include <limits>
#include <utility>

namespace vivfarm::coordinator {

namespace {
// Ids read a page at a time when the study opens: 512 kB of them at most.
constexpr std::size_t kIdPage = 65536;
// Stored leases read a page at a time (a cluster's worth is a few pages).
constexpr std::size_t kLeasePage = 4096;
}  // namespace

CaseStanding standing_of(const storage::CaseRecord& record) {
  CaseStanding standing;
  switch (record.state) {
    case storage::CaseState::pending:
      standing.stage = CaseStage::Pending;
      break;
    case storage::CaseState::leased:
      standing.stage = CaseStage::Leased;
      break;
    case storage::CaseState::done:
      standing.stage = CaseStage::Done;
      break;
    case storage::CaseState::failed:
      standing.stage = CaseStage::Failed;
      break;
  }
  standing.attempts = record.attempts;
  standing.last_failure = failure_kind_from_string(record.failure_kind);
  standing.lease_worker = record.lease_worker;
  return standing;
}

StoredCases::StoredCases(storage::StudyDb& db, study::StudyDefinition definition, OnLoad on_load)
    : db_(db), definition_(std::move(definition)), on_load_(std::move(on_load)) {}

Expected<StoredStudy> StoredCases::read_study() {
  StoredStudy study;
  auto counts = db_.state_counts();
  if (!counts) return counts.error();
  // A stored lease is voided when the coordinator opens: its case is pending.
  study.counts.pending = counts->pending + counts->leased;
  study.counts.done = counts->done;
  study.counts.failed = counts->failed;
  for (storage::CaseState state : {storage::CaseState::done, storage::CaseState::failed}) {
    std::int64_t after = std::numeric_limits<std::int64_t>::min();
    for (;;) {
      auto ids = db_.load_case_ids_page(state, after, kIdPage);
      if (!ids) return ids.error();
      for (std::int64_t id : *ids) study.settled.insert(id);
      if (ids->size() < kIdPage) break;
      after = ids->back();
    }
  }
  std::int64_t after = std::numeric_limits<std::int64_t>::min();
  for (;;) {
    auto leased = db_.load_cases_page(storage::CaseState::leased, after, kLeasePage, definition_);
    if (!leased) return leased.error();
    for (const storage::CaseRecord& record : *leased) {
      if (on_load_) on_load_(record);
      study.leased.push_back({record.definition.id, standing_of(record)});
    }
    if (leased->size() < kLeasePage) break;
    after = leased->back().definition.id;
  }
  return study;
}

Expected<std::vector<StoredCase>> StoredCases::pending_after(std::int64_t after, std::size_t limit) {
  auto records = db_.load_cases_page(storage::CaseState::pending, after, limit, definition_);
  if (!records) return records.error();
  std::vector<StoredCase> out;
  out.reserve(records->size());
  for (const storage::CaseRecord& record : *records) {
    if (on_load_) on_load_(record);
    out.push_back({record.definition.id, standing_of(record)});
  }
  return out;
}

Expected<std::optional<CaseStanding>> StoredCases::standing(std::int64_t case_id) {
  auto record = db_.find_case(case_id);
  if (!record) return record.error();
  if (!*record) return std::optional<CaseStanding>{};
  return std::optional<CaseStanding>(standing_of(**record));
}

}  // namespace vivfarm::coordinator
