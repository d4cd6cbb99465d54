// The race of a robust study (docs/robust-studies.md, "The race"): which designs get more
// scenarios and which stop, decided at round boundaries from the results of complete
// rounds only. A pure function: the same state and settings give the same decision, bit
// for bit, whatever order the results arrived in, so a study killed and resumed schedules
// the same cases.
//
// The rule is successive elimination on common random numbers (every design and the
// baseline run the same scenarios, so designs are compared pairwise, scenario by
// scenario): after each round a design stops when its norm is worse than that of one of the
// best designs (kRivals, the leader first) with a paired, Bonferroni-corrected Student-t
// confidence bound (the jackknife over scenario
// blocks gives the standard error of the norm's difference, a nonlinear function of the
// aggregates). The error budget 1 - confidence is spent over rounds, half in the first, a
// quarter in the second, and so on, so that the true best survives every round with at
// least the stated confidence. The survivors' scenarios double until the selection is
// resolved, the maximum is reached or the budget is spent.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "results/scenario_aggregate.hpp"

namespace vivfarm::results {

struct RaceSettings {
  std::int64_t min_scenarios = 4;        // every design's first round (whole blocks)
  std::int64_t max_scenarios = 32;       // no design gets more
  double confidence = 0.95;              // of keeping the best, and of the resolution
  double tolerance = 0.01;               // designs whose norms differ by less are equally good
  std::int64_t budget = 0;               // cases in all (baseline included); 0: no limit
  bool keep_front = false;               // also keep designs that may be on the front
  AggregateRule rule;                    // how a design's scenarios make its objectives
  std::int64_t scenarios_per_block = 1;  // one scenario per current file of the study
  std::uint64_t seed = 0;                // the bootstrap's, with the round
  int bootstrap_replicates = 2000;
};

// A design as the race sees it at a round boundary.
struct RaceDesign {
  std::int64_t id = 0;
  bool alive = true;                    // still in the race
  bool failed = false;                  // a run of it failed (diverged, invalid): out for good
  std::vector<ScenarioSample> samples;  // its scenarios' objectives, ascending scenario
};

struct RaceState {
  int round = 0;                         // the round just completed, from 0
  std::int64_t scenarios = 0;            // scenarios every alive design has run
  std::vector<RaceDesign> designs;       // ascending id
  std::vector<ScenarioSample> baseline;  // every scenario any design has run
  std::int64_t cases_spent = 0;          // cases of the study so far, the baseline's included
};

// A design's norm ||J / J_baseline|| (the selection rule's), over its scenarios with the
// baseline's aggregate over the same scenarios, and the difference to the selected
// design's norm with its confidence interval (paired, simultaneous at the race's level).
struct DesignStanding {
  std::int64_t id = 0;
  double norm = 0;
  double norm_se = 0;   // jackknife over scenario blocks; NaN with one block
  double diff = 0;      // norm - the selected design's norm
  double diff_low = 0;  // interval of diff
  double diff_high = 0;
  std::int64_t scenarios = 0;
  bool alive = true;
};

// The designs of least norm that every design is compared with at a round boundary: a design
// stops when any of them is confidently better. Comparing with more than the leader costs no
// error (the true best is still tested at most K - 1 times); the cap keeps a round of 10^5
// designs at a few million pair bounds.
inline constexpr std::size_t kRivals = 64;

// The fewest scenario blocks whose bootstrap probability may resolve a selection: a design
// that wins in every one of 8 blocks has a one-sided sign-test p of 2^-8 against each rival.
inline constexpr std::size_t kBlocksForProbability = 8;

enum class RaceEnding { running, resolved, max_reached, budget_spent, no_candidate };
const char* to_string(RaceEnding ending);

struct RaceDecision {
  std::vector<std::int64_t> stopped;     // designs that leave the race at this boundary
  std::vector<std::int64_t> continuing;  // designs still in it after the decision
  std::int64_t next_scenarios = 0;       // what each continuing design has after the next round
  RaceEnding ending = RaceEnding::running;
  std::optional<std::int64_t> selected;         // least norm among the designs still in the race
  double p_best = 0;                            // bootstrap estimate that the selected design is the best
  bool resolved = false;                        // p_best >= confidence, or all within the tolerance
  std::vector<std::int64_t> indistinguishable;  // in the race, not told apart from the selected
  std::vector<DesignStanding> standings;        // every design with samples, ascending id
  double level = 0;                             // per-comparison error level used this round
};

RaceDecision decide_round(const RaceState& state, const RaceSettings& settings);

// The scenarios the next round gives a design that has `now`: twice as many, whole blocks,
// at most the maximum.
std::int64_t next_scenario_count(std::int64_t now, const RaceSettings& settings);

// The norm of the aggregate of `design` over the baseline's aggregate, over the scenarios
// `design` has (the baseline's samples of the same scenarios). NaN when the baseline lacks one.
double scaled_aggregate_norm(const std::vector<ScenarioSample>& design,
                             const std::vector<ScenarioSample>& baseline, const AggregateRule& rule);

// The same norm with its standard error: the jackknife over scenario blocks, the baseline's
// samples of each block left out with the design's. The error is NaN with one block.
struct NormEstimate {
  double norm = 0;
  double se = 0;
};
NormEstimate scaled_aggregate_norm_se(const std::vector<ScenarioSample>& design,
                                      const std::vector<ScenarioSample>& baseline, const AggregateRule& rule,
                                      std::int64_t scenarios_per_block);

// The Student-t quantile at probability p with dof degrees of freedom (Boost.Math).
double student_t_quantile(double p, std::size_t dof);

}  // namespace vivfarm::results
