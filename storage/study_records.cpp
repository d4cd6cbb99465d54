#include "study_records.hpp"

#include "case_update_batch.hpp"

namespace vivfarm::storage {

const char* to_string(CaseState state) {
  switch (state) {
    case CaseState::pending: return "pending";
    case CaseState::leased: return "leased";
    case CaseState::done: return "done";
    case CaseState::failed: return "failed";
  }
  return "unknown";
}

const char* to_string(EventOutcome outcome) {
  switch (outcome) {
    case EventOutcome::applied: return "applied";
    case EventOutcome::duplicate: return "duplicate";
    case EventOutcome::stale: return "stale";
    case EventOutcome::unknown_case: return "unknown_case";
  }
  return "unknown";
}

}  // namespace vivfarm::storage
