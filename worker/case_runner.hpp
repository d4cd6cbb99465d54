// Running one case on a worker: the parsed study deck with the case's
// overrides applied, in the case's current, with the study's settings. The
// worker calls a CaseRunner from its solver threads; the one it uses unless
// told otherwise is solver_case_runner(), the embedded solver.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "proto/vivfarm.pb.h"
#include "solver/current/current_field.hpp"
#include "solver/deck/deck.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::worker {

struct CaseInput {
  std::int64_t case_id = 0;
  std::shared_ptr<const deck::Deck> deck;                 // shared, parsed once per text
  std::shared_ptr<const current::CurrentField> current;   // shared, parsed once per text
  std::vector<std::pair<std::string, double>> overrides;  // path, value; applied in order
  run::RunSettings settings;                              // progress is set by the runner
  double wall_limit_s = 0;                                // s, 0 = no limit
  std::string context;                                    // "case 17 (attempt 2)", for messages
};

// Runs one case and says what came of it: kind, message, t_diverged,
// metrics, stats and wall_s of the returned outcome are filled; the worker
// adds the rest. `cancel` turns true when the worker stops. Never throws.
using CaseRunner = std::function<wire::CaseOutcome(const CaseInput& input, const std::atomic<bool>& cancel)>;

// The embedded solver: a diverging run is an OUTCOME_DIVERGED with its time,
// a refused deck or override an OUTCOME_INVALID, a run past wall_limit_s an
// OUTCOME_TIMEOUT.
CaseRunner solver_case_runner();

}  // namespace vivfarm::worker
