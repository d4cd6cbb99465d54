// Aggregates of a design over its scenarios, against values worked by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "results/scenario_aggregate.hpp"

namespace vivfarm::results {
namespace {

std::vector<ScenarioSample> one_objective(const std::vector<double>& values,
                                          const std::vector<double>& weights = {}) {
  std::vector<ScenarioSample> out;
  for (std::size_t i = 0; i < values.size(); ++i)
    out.push_back({static_cast<std::int64_t>(i), weights.empty() ? 1.0 : weights[i], {values[i]}});
  return out;
}

TEST(ScenarioAggregate, MeanWorstAndCvarOfKnownSamples) {
  const auto x = one_objective({1, 2, 3, 4, 5});
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::mean})[0], 3.0);
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::worst})[0], 5.0);
  // CVaR at 0.6: the mean of the worst 40 % of the weight, {5, 4}.
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::cvar, 0.6})[0], 4.5);
  // At 0.7 the worst 30 % is 1.5 samples: all of 5 and half of 4, (5 + 2) / 1.5.
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::cvar, 0.7})[0], 7.0 / 1.5);
  // At 0 it is the mean.
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::cvar, 0.0})[0], 3.0);
}

TEST(ScenarioAggregate, WeightsCountAsTheirCurrentsShare) {
  // Two currents weighted 3 : 1: the mean is (3 * 2 + 1 * 6) / 4.
  const auto x = one_objective({2, 6}, {3, 1});
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::mean})[0], 3.0);
  // CVaR at 0.5 takes the worst half of the weight: all of 6 (weight 1) and 1 of 3 of 2.
  EXPECT_DOUBLE_EQ(aggregate(x, {AggregateKind::cvar, 0.5})[0], (6.0 + 2.0) / 2.0);
}

TEST(ScenarioAggregate, JackknifeErrorOfAMeanIsTheStandardError) {
  const std::vector<double> v{0.3, 1.7, 0.9, 2.2, 1.1, 0.4};
  const AggregateSummary s = summarize(one_objective(v), {AggregateKind::mean}, 1);
  double mean = 0;
  for (double x : v) mean += x;
  mean /= 6;
  double ss = 0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = std::sqrt(ss / 5);
  EXPECT_NEAR(s.value[0], mean, 1e-15);
  EXPECT_NEAR(s.sd[0], sd, 1e-15);
  EXPECT_NEAR(s.se[0], sd / std::sqrt(6.0), 1e-14);  // the jackknife of a mean is exact
  EXPECT_EQ(s.count, 6u);
}

TEST(ScenarioAggregate, OneBlockHasNoStandardError) {
  const AggregateSummary s = summarize(one_objective({1, 2}), {AggregateKind::mean}, 2);
  EXPECT_TRUE(std::isnan(s.se[0]));
}

TEST(ScenarioAggregate, KindsReadTheirSpelling) {
  EXPECT_EQ(*aggregate_kind_from("cvar"), AggregateKind::cvar);
  EXPECT_FALSE(aggregate_kind_from("median"));
}

}  // namespace
}  // namespace vivfarm::results
