// An ordered batch of changes to cases, written by StudyDb::apply in one
// transaction. Events apply in the order they were added, so a case requeued
// and leased again within one batch ends up leased.
#pragma once

#include <cstddef>
#include <cstdint>
#include <utility>
#include <variant>
#include <vector>

#include "storage/study_records.hpp"

namespace vivfarm::storage {

using CaseEvent = std::variant<CaseLease, CaseRequeue, CaseResult, CaseFailure>;

class CaseUpdateBatch {
 public:
  void lease(CaseLease lease) { events_.emplace_back(std::move(lease)); }
  void requeue(CaseRequeue requeue) { events_.emplace_back(std::move(requeue)); }
  void result(CaseResult result) { events_.emplace_back(std::move(result)); }
  void failure(CaseFailure failure) { events_.emplace_back(std::move(failure)); }

  const std::vector<CaseEvent>& events() const { return events_; }
  std::size_t size() const { return events_.size(); }
  bool empty() const { return events_.empty(); }
  void clear() { events_.clear(); }

 private:
  std::vector<CaseEvent> events_;
};

// What became of one event. Done and failed are final: nothing changes them.
enum class EventOutcome {
  applied,       // the change was written
  duplicate,     // a result or failure for a case already done or failed: ignored
  stale,         // a lease or requeue for a case already done or failed: ignored
  unknown_case,  // no case with that id: ignored
};

const char* to_string(EventOutcome outcome);

// Returned once the batch is committed; outcomes[i] belongs to events()[i].
struct BatchReport {
  std::vector<EventOutcome> outcomes;
  std::int64_t results_recorded = 0;  // new results (the ones to offer to the Pareto archive)
  std::int64_t failures_recorded = 0;
  std::int64_t duplicates = 0;
  std::int64_t stale = 0;
  std::int64_t unknown = 0;
};

}  // namespace vivfarm::storage
