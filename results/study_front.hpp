// The Pareto front of a study rebuilt from its recorded results, with the
// baseline reference and the selected design. The coordinator keeps the same
// thing incrementally; rebuilding from the database gives the identical set.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "base/expected.hpp"
#include "results/objectives.hpp"
#include "results/pareto_archive.hpp"
#include "storage/study_db.hpp"
#include "storage/study_records.hpp"

namespace vivfarm::results {

// The front is over design cases: the baseline is the reference every design
// is measured against, not a candidate (docs/model-equations.md sections 5 and 6).
struct StudyFront {
  explicit StudyFront(std::size_t objectives) : archive(objectives) {}
  ParetoArchive archive;
  std::optional<Objectives> baseline;    // J of the baseline, once its result is in
  std::optional<std::int64_t> selected;  // needs the baseline and a non-empty front
};

// Offers one recorded result to `front`: a baseline result sets the reference
// (and re-selects), a design result goes to the archive. Returns the archive's
// outcome (entered = false for the baseline).
ParetoInsertOutcome offer_result(StudyFront& front, const storage::CaseResult& result, bool is_baseline);

// Rebuilds from everything recorded, over `objectives` objectives (the study's
// objective_names). `cases` tells which id is the baseline.
StudyFront rebuild_front(const std::vector<storage::CaseRecord>& cases,
                         const std::vector<storage::CaseResult>& results, std::size_t objectives);

// The same front, rebuilt from the results `db` holds, read `page` results at a time: what
// stays in memory is the front's members, never the study's results (a study of a million).
Expected<StudyFront> rebuild_front(storage::StudyDb& db, std::size_t objectives, std::size_t page = 4096);

}  // namespace vivfarm::results
