// One stored case run again as the study ran it: its deck rebuilt from the stored texts and
// overrides (study::case_deck), its current (its scenario's, in a robust study), the study's
// settings (study::run_settings, as a worker runs it), with its time series recorded. The
// same inputs give the same bits, so the re-run's metrics equal the stored result's
// (`vivfarm simulate --db --case` runs the same).
#pragma once

#include <functional>
#include <optional>

#include "base/expected.hpp"
#include "report/run_series.hpp"
#include "solver/run/simulate.hpp"
#include "storage/study_records.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::report {

struct CaseRerun {
  study::CaseDef case_def;
  run::RunResult result;
  RunSeries series;
  // The stored result of the case, if it has one, and whether the re-run equals it bit for
  // bit (E_VIV, E_drag and every P2P).
  std::optional<storage::CaseResult> stored;
  bool matches_stored = false;
};

// `progress(t)` is called now and then with the simulated time (s), from the calling thread;
// it returns false to cancel. Errors: the deck or current cannot be rebuilt, or the run is
// refused; a run that diverges is a result (status Diverged).
Expected<CaseRerun> rerun_case(const study::StudyDefinition& definition, const study::CaseDef& c,
                               const std::optional<storage::CaseResult>& stored,
                               std::function<bool(double)> progress = {});

// The run's metrics equal the stored ones exactly.
bool same_metrics(const run::RunResult& run, const storage::CaseMetrics& stored);

}  // namespace vivfarm::report
