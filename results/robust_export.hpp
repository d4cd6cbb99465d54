// The exports of a robust study (docs/storage.md, "Export"; docs/robust-studies.md):
// `results` and `pareto` hold one row per design, its aggregate objectives with their
// spread, standard error and count, its norm, and where it stands in the race; `cases`
// holds one row per run (design, scenario), for plain studies too.
#pragma once

#include <cstdint>
#include <ostream>

#include "results/csv_export.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::results {

// The export of a study with scenarios, kind results or pareto.
std::int64_t write_robust_export(const storage::StudySnapshot& snapshot, ExportKind kind, std::ostream& out,
                                 const ExportOptions& options);

// One row per case with an outcome: design, scenario (empty in a plain study), its current's
// weight and perturbation, status, the raw metrics and the solver statistics.
std::int64_t write_cases_export(const storage::StudySnapshot& snapshot, std::ostream& out);

}  // namespace vivfarm::results
