// A design judged over scenarios (docs/robust-studies.md): its objective vectors under
// the study's scenarios, aggregated into one vector (the mean by default, or the worst
// case, or the CVaR at a level), with the spread, standard error and count that say how
// far that aggregate can be trusted. Pure functions of the samples: no storage, no I/O.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::results {

enum class AggregateKind { mean, worst, cvar };

struct AggregateRule {
  AggregateKind kind = AggregateKind::mean;
  double cvar_level = 0.9;  // CVaR only: the mean of the worst 1 - level of the weight, 0 <= level < 1
};

// "mean", "worst", "cvar": the spelling of the spec and the exports.
const char* to_string(AggregateKind kind);
Expected<AggregateKind> aggregate_kind_from(const std::string& name);

// One scenario's outcome for one design: the objective vector J (all minimised) and the
// scenario's weight (its current's weight in the study, 1 for a perturbation alone).
struct ScenarioSample {
  std::int64_t scenario = 0;  // the study's scenario index
  double weight = 1.0;
  std::vector<double> objectives;
};

// Per objective: the aggregate, the weighted standard deviation of the samples, the
// standard error of the aggregate (delete-one-block jackknife, the usual s/sqrt(n) for an
// unweighted mean) and the number of scenarios.
struct AggregateSummary {
  std::vector<double> value;
  std::vector<double> sd;
  std::vector<double> se;  // NaN with fewer than two blocks
  std::size_t count = 0;
};

// The aggregate of one objective over samples (values[i] with weights[i] > 0).
double aggregate_one(const std::vector<double>& values, const std::vector<double>& weights,
                     const AggregateRule& rule);

// The aggregate vector over `samples` (every sample the same length). Empty when there is
// no sample.
std::vector<double> aggregate(const std::vector<ScenarioSample>& samples, const AggregateRule& rule);

// The aggregate with its spread. `block_of(scenario)` groups scenarios into blocks (one
// scenario of each of the study's current files): the jackknife leaves one block out.
AggregateSummary summarize(const std::vector<ScenarioSample>& samples, const AggregateRule& rule,
                           std::int64_t scenarios_per_block);

}  // namespace vivfarm::results
