// Spearman's rank correlation on cases with known answers.
#include <gtest/gtest.h>

#include <cmath>

#include "report/rank_correlation.hpp"

namespace vivfarm::report {
namespace {

TEST(RankCorrelation, TiesShareTheirMeanRank) {
  EXPECT_EQ(ranks({10, 20, 20, 5}), (std::vector<double>{2, 3.5, 3.5, 1}));
}

TEST(RankCorrelation, IsOneForAnyIncreasingMapAndMinusOneForADecreasingOne) {
  const std::vector<double> x{1, 2, 3, 4, 5, 6};
  std::vector<double> up, down;
  for (double v : x) {
    up.push_back(std::exp(v));  // monotone, far from linear: Pearson's would be below 1
    down.push_back(-v * v * v);
  }
  EXPECT_DOUBLE_EQ(spearman(x, up), 1.0);
  EXPECT_DOUBLE_EQ(spearman(x, down), -1.0);
}

TEST(RankCorrelation, MatchesTheTextbookFormulaWithoutTies) {
  // rho = 1 - 6 sum d^2 / (n (n^2 - 1)); ranks of b: 2 1 4 3 5, d = -1 1 -1 1 0, sum d^2 = 4,
  // rho = 1 - 24 / 120 = 0.8.
  EXPECT_NEAR(spearman({1, 2, 3, 4, 5}, {20, 10, 40, 30, 50}), 0.8, 1e-15);
}

TEST(RankCorrelation, IsUndefinedWithTooFewPairsOrAConstantSide) {
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {3, 4})));
  EXPECT_TRUE(std::isnan(spearman({1, 2, 3}, {7, 7, 7})));
  // Non-finite pairs are left out: three finite pairs remain, in order.
  EXPECT_DOUBLE_EQ(spearman({1, NAN, 2, 3}, {5, 1, 6, 7}), 1.0);
}

}  // namespace
}  // namespace vivfarm::report
