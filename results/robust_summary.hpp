// What a user is told of a robust study (`status`, `run`'s summary, the report): where the
// race stands, the selected design with its change against the baseline and intervals,
// whether the selection is resolved, and the designs it cannot be told from.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "results/robust_study.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::results {

struct RobustSummary {
  bool races = false;
  int round = 0;                          // the round under way (or the last one)
  std::int64_t designs = 0;               // designs of the study (the baseline not counted)
  std::int64_t designs_in_race = 0;       // not stopped, not failed
  std::int64_t scenarios_per_design = 0;  // what a design still in the race has (or will have, this round)
  std::int64_t runs_done = 0;             // cases with an outcome
  std::int64_t runs_planned = 0;          // cases made so far
  std::int64_t budget = 0;                // 0: none
  std::optional<RaceEnding> ending;       // set once the race has ended
  double confidence = 0.95;
  std::optional<std::int64_t> selected;
  double norm = 0, norm_se = 0;  // the selected design's
  double p_best = 0;             // from the last decision (1 when nothing is left to compare)
  bool resolved = false;
  std::vector<std::int64_t> indistinguishable;
  std::optional<std::int64_t> runner_up;  // the next least norm among those still in the race
  double runner_up_norm = 0;
  std::vector<std::string> objective_names;
  std::vector<RobustStudy::Change> change;  // the selected design's, per objective
};

Expected<RobustSummary> summarize_robust(const storage::StudySnapshot& snapshot);

}  // namespace vivfarm::results
