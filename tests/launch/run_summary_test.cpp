// The summary of a study: the selected design's gap to the next front member, by hand
// computed norms, and what a stored study that has not run yet holds.
#include "launch/run_summary.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/launch/launch_study.hpp"

namespace vivfarm::launch_test {
namespace {

using launch::selection_gap;

// A front of `members` against `baseline`, its selection as the coordinator makes it.
results::StudyFront front_of(const std::vector<std::pair<std::int64_t, results::Objectives>>& members,
                             std::optional<results::Objectives> baseline) {
  results::StudyFront front(5);  // |E_drag|, |E_VIV| and three sensors' P2P
  for (const auto& [id, j] : members) front.archive.insert(id, j);
  front.baseline = baseline;
  if (baseline) front.selected = results::select_closest_to_reference(front.archive, *baseline);
  return front;
}

TEST(SelectionGap, IsTheNextMembersNormOverTheSelectedOnes) {
  // J / J_baseline: case 4 is (0.6, 0.8, 0, 0, 0), norm 1; case 9 is (1.2, 0, 0, 0, 1.6),
  // norm 2: 100 % further. Case 7, (0, 0, 3, 0, 0), is on the front too, at norm 3.
  const results::Objectives baseline{10, 20, 1, 1, 1};
  const auto front =
      front_of({{4, {6, 16, 0, 0, 0}}, {9, {12, 0, 0, 0, 1.6}}, {7, {0, 0, 3, 0, 0}}}, baseline);
  const auto gap = selection_gap(front);
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->selected, 4);
  ASSERT_TRUE(gap->compared);
  EXPECT_DOUBLE_EQ(gap->norm, 1.0);
  EXPECT_EQ(gap->next_id, 9);
  EXPECT_DOUBLE_EQ(gap->next_norm, 2.0);
  ASSERT_TRUE(gap->gap_percent);
  EXPECT_DOUBLE_EQ(*gap->gap_percent, 100.0);
  EXPECT_TRUE(gap->resolved());
}

TEST(SelectionGap, BelowTenPercentTheChoiceIsNotResolved) {
  // Norms 1 and 1.05: 5 % apart, within what a 1e-4 change of the current moves a design.
  const results::Objectives baseline{1, 1, 1, 1, 1};
  const auto gap = selection_gap(front_of({{1, {1, 0, 0, 0, 0}}, {2, {0, 1.05, 0, 0, 0}}}, baseline));
  ASSERT_TRUE(gap && gap->gap_percent);
  EXPECT_NEAR(*gap->gap_percent, 5.0, 1e-12);
  EXPECT_FALSE(gap->resolved());
}

TEST(SelectionGap, AMemberAtTheOriginHasNoRelativeGap) {
  const results::Objectives baseline{1, 1, 1, 1, 1};
  // Zeros dominate every vector of non-negative J, so the second member has a negative one:
  // no study makes that, but the summary must not divide by the norm 0.
  const auto gap = selection_gap(front_of({{1, {0, 0, 0, 0, 0}}, {2, {-1, 1, 0, 0, 0}}}, baseline));
  ASSERT_TRUE(gap);
  EXPECT_TRUE(gap->compared);
  EXPECT_EQ(gap->norm, 0.0);
  EXPECT_FALSE(gap->gap_percent);
  EXPECT_TRUE(gap->resolved());
}

TEST(SelectionGap, OneMemberIsSelectedWithNothingToCompare) {
  const auto gap = selection_gap(front_of({{3, {1, 2, 3, 4, 5}}}, results::Objectives{1, 1, 1, 1, 1}));
  ASSERT_TRUE(gap);
  EXPECT_EQ(gap->selected, 3);
  EXPECT_FALSE(gap->compared);
}

TEST(SelectionGap, NoneWithoutABaseline) {
  EXPECT_FALSE(selection_gap(front_of({{3, {1, 2, 3, 4, 5}}}, std::nullopt)));
}

TEST(RunSummary, OfAStudyNotRunYetEveryCaseIsPending) {
  ScratchDir dir;
  const fs::path db = stored_study(dir.path(), LaunchStudy{.n_designs = 3});
  ASSERT_FALSE(db.empty());
  auto s = launch::summarize_study(db.string());
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->counts.pending, 4);  // the baseline and 3 designs
  EXPECT_EQ(s->counts.total(), 4);
  EXPECT_FALSE(s->complete());
  EXPECT_FALSE(s->comparable());
  EXPECT_FALSE(s->baseline_failed);
  EXPECT_TRUE(s->failures.empty());
  EXPECT_TRUE(s->front.empty());
  EXPECT_FALSE(s->has_baseline);
  EXPECT_FALSE(s->selection);
}

TEST(RunSummary, OfAMissingDatabaseIsAnErrorNamingIt) {
  ScratchDir dir;
  const fs::path db = dir.path() / "none.db";
  auto s = launch::summarize_study(db.string());
  ASSERT_FALSE(s);
  EXPECT_NE(s.error().message.find(db.string()), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace vivfarm::launch_test
