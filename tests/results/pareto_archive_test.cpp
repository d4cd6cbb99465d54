// The incremental archive against a brute-force O(n^2) non-dominated filter
// written independently here, on random data with and without ties.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <vector>

#include "results/pareto_archive.hpp"

namespace vivfarm::results {
namespace {

using Points = std::vector<std::vector<double>>;

// The paper's definition, spelt out: a dominates b iff a <= b in every
// component and a < b in at least one.
bool brute_dominates(const std::vector<double>& a, const std::vector<double>& b) {
  bool strictly_better_somewhere = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    if (a[k] > b[k]) return false;
    if (a[k] < b[k]) strictly_better_somewhere = true;
  }
  return strictly_better_somewhere;
}

// Ids (= indices) of the points no other point dominates.
std::vector<std::int64_t> brute_front(const Points& points) {
  std::vector<std::int64_t> front;
  for (std::size_t i = 0; i < points.size(); ++i) {
    bool dominated = false;
    for (std::size_t j = 0; j < points.size() && !dominated; ++j) {
      dominated = j != i && brute_dominates(points[j], points[i]);
    }
    if (!dominated) front.push_back(static_cast<std::int64_t>(i));
  }
  return front;
}

enum class Shape { uniform, integer_grid, anti_correlated };

Points random_points(std::size_t n, std::size_t dim, Shape shape, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> grid(0, 3);  // 4 levels: many ties and exact duplicates
  Points points(n, std::vector<double>(dim));
  for (auto& p : points) {
    if (shape == Shape::uniform) {
      for (auto& x : p) x = u(rng);
    } else if (shape == Shape::integer_grid) {
      for (auto& x : p) x = grid(rng);
    } else {
      // Near the simplex sum(x) = 1: most points are mutually non-dominated.
      double sum = 0.0;
      for (auto& x : p) sum += (x = u(rng));
      for (auto& x : p) x = x / sum + 0.01 * u(rng);
    }
  }
  return points;
}

ParetoArchive build(const Points& points, const std::vector<std::size_t>& order) {
  ParetoArchive archive(points.empty() ? 5 : points[0].size());
  for (std::size_t i : order) archive.insert(static_cast<std::int64_t>(i), points[i]);
  return archive;
}

std::vector<std::size_t> identity(std::size_t n) {
  std::vector<std::size_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = i;
  return order;
}

struct FrontCase {
  std::size_t n;
  std::size_t dim;
  Shape shape;
};

class ParetoAgainstBruteForce : public ::testing::TestWithParam<FrontCase> {};

TEST_P(ParetoAgainstBruteForce, SameSetInAnyInsertionOrder) {
  const FrontCase fc = GetParam();
  const Points points = random_points(fc.n, fc.dim, fc.shape, 12345u + static_cast<std::uint32_t>(fc.n));
  const std::vector<std::int64_t> expected = brute_front(points);
  auto order = identity(fc.n);
  std::mt19937 rng(99);
  for (int permutation = 0; permutation < 5; ++permutation) {
    ParetoArchive archive = build(points, order);
    EXPECT_EQ(archive.case_ids(), expected) << "permutation " << permutation;
    std::shuffle(order.begin(), order.end(), rng);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sizes, ParetoAgainstBruteForce,
    ::testing::Values(FrontCase{0, 5, Shape::uniform}, FrontCase{1, 5, Shape::uniform},
                      FrontCase{50, 5, Shape::uniform}, FrontCase{500, 5, Shape::uniform},
                      FrontCase{2000, 5, Shape::uniform}, FrontCase{50, 5, Shape::integer_grid},
                      FrontCase{500, 5, Shape::integer_grid}, FrontCase{2000, 5, Shape::integer_grid},
                      FrontCase{500, 2, Shape::integer_grid}, FrontCase{500, 5, Shape::anti_correlated},
                      FrontCase{1000, 3, Shape::anti_correlated}));

TEST(ParetoArchive, GridDataReallyHasDuplicatesOnTheFront) {
  // Guards the test data: 2000 points on a 4-level grid in 5-D (1024 cells)
  // must repeat some vector on the front, or the duplicate rule goes untested.
  const Points points = random_points(2000, 5, Shape::integer_grid, 12345u + 2000u);
  const auto front = brute_front(points);
  std::set<std::vector<double>> distinct;
  for (auto id : front) distinct.insert(points[static_cast<std::size_t>(id)]);
  EXPECT_LT(distinct.size(), front.size());
}

TEST(ParetoArchive, InsertReportsEntryAndEvictionsExactly) {
  const Points points = random_points(400, 4, Shape::integer_grid, 7u);
  ParetoArchive archive(4);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto before = archive.case_ids();
    const auto outcome = archive.insert(static_cast<std::int64_t>(i), points[i]);
    const auto after = archive.case_ids();
    // Entered iff no member before dominated the new point.
    bool dominated = false;
    for (auto id : before)
      dominated = dominated || brute_dominates(points[static_cast<std::size_t>(id)], points[i]);
    EXPECT_EQ(outcome.entered, !dominated) << "point " << i;
    // Evicted = the members before that the new point dominates.
    std::vector<std::int64_t> expected_evicted;
    for (auto id : before) {
      if (brute_dominates(points[i], points[static_cast<std::size_t>(id)])) expected_evicted.push_back(id);
    }
    EXPECT_EQ(outcome.evicted, expected_evicted) << "point " << i;
    EXPECT_EQ(after.size(), before.size() - expected_evicted.size() + (outcome.entered ? 1 : 0));
  }
}

TEST(ParetoArchive, IdenticalVectorsAreBothKept) {
  ParetoArchive archive(3);
  EXPECT_TRUE(archive.insert(7, std::vector<double>{1, 2, 3}).entered);
  EXPECT_TRUE(archive.insert(4, std::vector<double>{1, 2, 3}).entered);
  EXPECT_EQ(archive.case_ids(), (std::vector<std::int64_t>{4, 7}));
  // A point dominating both evicts both.
  const auto outcome = archive.insert(9, std::vector<double>{1, 2, 2.5});
  EXPECT_TRUE(outcome.entered);
  EXPECT_EQ(outcome.evicted, (std::vector<std::int64_t>{4, 7}));
  EXPECT_EQ(archive.case_ids(), (std::vector<std::int64_t>{9}));
}

TEST(ParetoArchive, SameIdTwiceChangesNothing) {
  ParetoArchive archive(2);
  EXPECT_TRUE(archive.insert(1, std::vector<double>{1, 2}).entered);
  EXPECT_FALSE(archive.insert(1, std::vector<double>{1, 2}).entered);
  EXPECT_EQ(archive.size(), 1u);
}

TEST(ParetoArchive, NonFiniteOrWrongLengthNeverEnters) {
  ParetoArchive archive(2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(archive.insert(1, std::vector<double>{nan, 0}).entered);
  EXPECT_FALSE(archive.insert(2, std::vector<double>{0, inf}).entered);
  EXPECT_FALSE(archive.insert(3, std::vector<double>{0, 0, 0}).entered);
  EXPECT_TRUE(archive.empty());
}

TEST(ParetoArchive, DominationIsNonStrict) {
  using V = std::vector<double>;
  EXPECT_TRUE(dominates(V{1, 2}, V{1, 3}));   // equal in one, better in the other
  EXPECT_FALSE(dominates(V{1, 2}, V{1, 2}));  // identical: neither dominates
  EXPECT_FALSE(dominates(V{1, 3}, V{2, 2}));  // a trade-off
  EXPECT_FALSE(dominates(V{1, 3}, V{1, 2}));
}

TEST(ParetoSelection, SmallestNormOfRatiosToTheBaseline) {
  ParetoArchive archive(2);
  // Reference (10, 1). Ratios: id 1 -> (0.2, 0.9), |.|^2 = 0.85;
  // id 2 -> (0.6, 0.5), |.|^2 = 0.61; id 3 -> (0.9, 0.1), |.|^2 = 0.82.
  // Unscaled, id 1 (2, 0.9) would be the closest to the origin: the scaling matters.
  archive.insert(1, std::vector<double>{2, 0.9});
  archive.insert(2, std::vector<double>{6, 0.5});
  archive.insert(3, std::vector<double>{9, 0.1});
  ASSERT_EQ(archive.size(), 3u);
  EXPECT_EQ(select_closest_to_reference(archive, std::vector<double>{10, 1}), 2);
}

TEST(ParetoSelection, TiesGoToTheLowestCaseId) {
  ParetoArchive archive(2);
  // Ratios (0.5, 0) and (0, 0.5) against reference (2, 2): equal norms.
  archive.insert(8, std::vector<double>{1, 0});
  archive.insert(5, std::vector<double>{0, 1});
  archive.insert(6, std::vector<double>{0, 1});  // identical to 5, also on the front
  EXPECT_EQ(select_closest_to_reference(archive, std::vector<double>{2, 2}), 5);
}

TEST(ParetoSelection, MatchesAnExhaustiveSearchOnRandomFronts) {
  const Points points = random_points(1500, 5, Shape::uniform, 2024u);
  const std::vector<double> reference{0.3, 0.5, 0.7, 0.2, 0.9};
  ParetoArchive archive = build(points, identity(points.size()));
  std::int64_t best = -1;
  double best_norm = std::numeric_limits<double>::infinity();
  for (auto id : brute_front(points)) {
    double s = 0.0;
    for (std::size_t k = 0; k < 5; ++k)
      s += std::pow(points[static_cast<std::size_t>(id)][k] / reference[k], 2);
    if (s < best_norm) {
      best_norm = s;
      best = id;
    }
  }
  EXPECT_EQ(select_closest_to_reference(archive, reference), best);
}

TEST(ParetoSelection, EmptyFrontSelectsNothing) {
  ParetoArchive archive(5);
  EXPECT_FALSE(select_closest_to_reference(archive, std::vector<double>{1, 1, 1, 1, 1}).has_value());
}

}  // namespace
}  // namespace vivfarm::results
