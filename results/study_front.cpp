#include "results/study_front.hpp"

#include <algorithm>
#include <limits>
#include <unordered_set>

namespace vivfarm::results {
namespace {

void reselect(StudyFront& front) {
  if (!front.baseline) {
    front.selected.reset();
    return;
  }
  front.selected = select_closest_to_reference(front.archive, *front.baseline);
}

}  // namespace

ParetoInsertOutcome offer_result(StudyFront& front, const storage::CaseResult& result, bool is_baseline) {
  const Objectives j = objectives_of(result.metrics);
  if (is_baseline) {
    front.baseline = j;
    reselect(front);
    return {};
  }
  ParetoInsertOutcome outcome = front.archive.insert(result.case_id, j);
  if (outcome.entered) reselect(front);
  return outcome;
}

StudyFront rebuild_front(const std::vector<storage::CaseRecord>& cases,
                         const std::vector<storage::CaseResult>& results, std::size_t objectives) {
  std::unordered_set<std::int64_t> baseline_ids;
  for (const auto& c : cases) {
    if (c.definition.is_baseline()) baseline_ids.insert(c.definition.id);
  }
  StudyFront front(objectives);
  for (const auto& r : results) {
    const bool is_baseline = baseline_ids.count(r.case_id) != 0;
    if (is_baseline) {
      front.baseline = objectives_of(r.metrics);
    } else {
      front.archive.insert(r.case_id, objectives_of(r.metrics));
    }
  }
  reselect(front);
  return front;
}

Expected<StudyFront> rebuild_front(storage::StudyDb& db, std::size_t objectives, std::size_t page) {
  StudyFront front(objectives);
  // In ascending case id, as the whole-study rebuild: the same inserts in the same order.
  std::int64_t after = std::numeric_limits<std::int64_t>::min();
  page = std::max<std::size_t>(page, 1);
  for (;;) {
    auto results = db.load_results_page(after, page);
    if (!results) return results.error();
    for (const storage::StoredResult& r : *results) {
      if (r.is_baseline) {
        front.baseline = objectives_of(r.result.metrics);
      } else {
        front.archive.insert(r.result.case_id, objectives_of(r.result.metrics));
      }
    }
    if (results->size() < page) break;
    after = results->back().result.case_id;
  }
  reselect(front);
  return front;
}

}  // namespace vivfarm::results
