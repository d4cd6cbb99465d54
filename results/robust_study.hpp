// A robust study's results as they arrive (docs/robust-studies.md): each design's runs
// under its scenarios, its aggregate objectives with their uncertainty, the Pareto front
// over the aggregates, the selected design, and the race's rounds. The coordinator keeps
// one as results commit; status, export and report build one from the database. The same
// cases, results and decisions give the same state whatever order they were offered in.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "results/pareto_archive.hpp"
#include "results/race_policy.hpp"
#include "results/scenario_aggregate.hpp"
#include "storage/study_db.hpp"
#include "study/robust_plan.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::results {

// One design (or the baseline) over the scenarios it has run.
struct DesignAggregate {
  std::int64_t design_id = 0;
  bool baseline = false;
  AggregateSummary objectives;         // its aggregate J with sd, se and count
  std::int64_t scenarios_done = 0;     // runs with a result
  std::int64_t scenarios_planned = 0;  // cases made for it so far
  bool failed = false;                 // a run of it failed: it is out of the front and the race
  bool in_race = true;                 // not stopped by a decision (always true without a race)
  double norm = 0;                     // ||J / J_baseline|| over its scenarios (NaN until it can be told)
  double norm_se = 0;                  // jackknife
};

class RobustStudy {
 public:
  // `definition` must have a robust plan.
  explicit RobustStudy(const study::StudyDefinition& definition);
  // Builds from everything a database holds (cases, results, recorded decisions).
  static Expected<RobustStudy> from_snapshot(const storage::StudySnapshot& snapshot);

  void add_case(const study::CaseDef& c, storage::CaseState state);
  void offer_result(const storage::CaseResult& result);  // the case must have been added
  void offer_failure(std::int64_t case_id);
  // A decision of the race, made now or read back: its stopped designs leave the race.
  void apply_decision(int round, const RaceDecision& decision);

  const study::RobustPlan& plan() const { return plan_; }
  bool races() const { return plan_.race.has_value(); }
  int current_round() const { return current_round_; }
  // Every case of the current round has its outcome, and its decision is not yet made.
  bool decision_due() const;
  // The race has ended (or there is none): no more rounds.
  bool race_over() const { return !races() || ended_.has_value(); }
  std::optional<RaceEnding> ending() const { return ended_; }
  const std::vector<RaceDecision>& decisions() const { return decisions_; }

  // What the race decides from at the current round's end, and the decision itself.
  RaceState race_state() const;
  RaceSettings race_settings() const;
  RaceDecision decide() const;
  // The next round's cases after `decision` (none when the race ends), ids from `first_id`.
  std::vector<study::CaseDef> next_round_cases(const RaceDecision& decision, std::int64_t first_id) const;

  // Every design with at least one result, the baseline first (design 0), ascending id.
  std::vector<DesignAggregate> designs() const;
  // A design's change against the baseline per objective, (A_d / A_baseline - 1) * 100 over
  // the design's scenarios, with a two-sided interval at `confidence` (Student t on the
  // jackknife over blocks of the paired ratio; NaN bounds with one block).
  struct Change {
    double pct = 0, low = 0, high = 0;
  };
  std::vector<Change> change_against_baseline(std::int64_t design_id, double confidence) const;
  // The baseline's aggregate over the scenarios `design_id` has run (its d_ columns' reference).
  std::vector<double> baseline_aggregate_over(std::int64_t design_id) const;
  // Designs on the front: no failed run, at least the first round's scenarios, and not
  // dominated by another such design's aggregate (exact, brute force over the aggregates).
  std::vector<std::int64_t> front() const;
  // The least norm among designs on the front (with a race: among those still in it, as the
  // last decision has it); nullopt before the baseline has the scenarios to compare.
  std::optional<std::int64_t> selected() const;
  std::int64_t cases_total() const { return static_cast<std::int64_t>(case_design_.size()); }
  std::int64_t next_case_id() const { return case_design_.empty() ? 0 : case_design_.rbegin()->first + 1; }

  AggregateRule rule() const;

 private:
  struct Design {
    std::int64_t id = 0;
    bool baseline = false;
    study::CaseDef definition;                            // a case of it, for the next rounds' cases
    std::map<std::int64_t, std::vector<double>> samples;  // scenario -> J
    std::int64_t planned = 0;
    bool failed = false;
    bool in_race = true;
  };
  std::vector<ScenarioSample> samples_of(const Design& d, std::int64_t below_scenario) const;
  const Design* baseline() const;

  study::RobustPlan plan_;
  std::size_t objectives_ = 0;
  std::map<std::int64_t, Design> designs_;              // by design id
  std::map<std::int64_t, std::int64_t> case_design_;    // case id -> design id
  std::map<std::int64_t, std::int64_t> case_scenario_;  // case id -> scenario
  std::map<std::int64_t, int> case_round_;              // case id -> round
  std::map<int, std::int64_t> open_cases_;              // round -> cases without an outcome
  std::map<std::int64_t, bool> final_;                  // case id -> has its outcome
  int current_round_ = 0;
  std::vector<RaceDecision> decisions_;  // by round
  std::optional<RaceEnding> ended_;
  // designs() and front(), kept until the next change (status asks for them often).
  mutable std::optional<std::vector<DesignAggregate>> designs_cache_;
  mutable std::optional<std::vector<std::int64_t>> front_cache_;
  void changed() {
    designs_cache_.reset();
    front_cache_.reset();
  }
};

// A decision as the study database records it (storage::RaceRoundRecord::decision_json).
std::string decision_to_json(const RaceDecision& decision);
Expected<RaceDecision> decision_from_json(const std::string& text);

}  // namespace vivfarm::results
