#include "storage/study_records.hpp"

#include "storage/case_update_batch.hpp"

namespace vivfarm::storage {

const char* to_string(CaseState state) {
  switch (state) {
    case CaseState::pending:
      return "pending";
    case CaseState::leased:
      return "leased";
    case CaseState::done:
      return "done";
    case CaseState::failed:
      return "failed";
  }
  return "unknown";
}

const char* to_string(EventOutcome outcome) {
  switch (outcome) {
    case EventOutcome::applied:
      return "applied";
    case EventOutcome::duplicate:
      return "duplicate";
    case EventOutcome::stale:
      return "stale";
    case EventOutcome::unknown_case:
      return "unknown_case";
  }
  return "unknown";
}

void StateCounts::add(CaseState state) {
  switch (state) {
    case CaseState::pending:
      ++pending;
      break;
    case CaseState::leased:
      ++leased;
      break;
    case CaseState::done:
      ++done;
      break;
    case CaseState::failed:
      ++failed;
      break;
  }
}

StateCounts count_states(const std::vector<CaseRecord>& cases) {
  StateCounts counts;
  for (const CaseRecord& c : cases) counts.add(c.state);
  return counts;
}

}  // namespace vivfarm::storage
