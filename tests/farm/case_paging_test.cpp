// The scheduler paging a study from its database (CaseBook::page_from over StoredCases): a
// real study file, a window far smaller than the study, and a hand-stepped clock. It holds
// only the cases in flight, leases every case once in id order with a requeued case first,
// and decides about the cases it does not hold exactly as when it held them all.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>
#include <set>

#include "coordinator/case_scheduler.hpp"
#include "coordinator/stored_cases.hpp"
#include "tests/farm/farm_study.hpp"

namespace vivfarm::farm_test {
namespace {

using coordinator::CaseScheduler;
using coordinator::CaseStage;
using coordinator::FailureAction;
using coordinator::FailureKind;
using coordinator::OutcomeDecision;
using coordinator::StoredCases;

// Far smaller than the studies below, so that each is paged in several windows.
constexpr std::size_t kWindow = 8;

class PagingTest : public ::testing::Test {
 protected:
  PagingTest() {
    policy_.peer_timeout_ms = 2000;
    policy_.lease_duration_ms = 10000;
  }

  // The writer on `path`, and a scheduler paging it (stored leases read, then voided).
  void open(const fs::path& path) {
    auto db = storage::StudyDb::open(path.string());
    ASSERT_TRUE(db) << db.error().message;
    db_.emplace(std::move(*db));
    auto definition = db_->load_definition();
    ASSERT_TRUE(definition) << definition.error().message;
    stored_.emplace(*db_, std::move(*definition));
    auto study = stored_->read_study();
    ASSERT_TRUE(study) << study.error().message;
    ASSERT_TRUE(db_->reset_leases());
    scheduler_.emplace(policy_, [this] { return now_; });
    scheduler_->page_from(*stored_, std::move(*study), kWindow);
  }

  // What the coordinator commits of these leases, so that the store's pages see them.
  void commit_leases(const std::vector<coordinator::Assignment>& given) {
    storage::CaseUpdateBatch batch;
    for (const auto& a : given) batch.lease({a.case_id, "a:1", 1});
    ASSERT_TRUE(db_->apply(batch));
  }
  void commit_result(std::int64_t case_id) {
    storage::CaseUpdateBatch batch;
    storage::CaseResult result;
    result.case_id = case_id;
    result.metrics.p2p = {0.1, 0.1, 0.1};
    batch.result(result);
    ASSERT_TRUE(db_->apply(batch));
  }

  coordinator::SchedulingPolicy policy_;
  coordinator::TimeMs now_ = 1000;
  std::optional<storage::StudyDb> db_;
  std::optional<StoredCases> stored_;
  std::optional<CaseScheduler> scheduler_;
};

TEST_F(PagingTest, EveryCaseIsLeasedOnceInIdOrderHoldingOnlyTheWindowAndTheCasesInFlight) {
  TempDir dir;
  const fs::path path = stored_study(dir.path(), 40);  // the baseline and 40 designs
  open(path);
  CaseScheduler& s = *scheduler_;
  EXPECT_EQ(s.counts().pending, 41);  // counted, not held: nothing is paged in yet
  EXPECT_EQ(s.cases_held(), 0u);

  constexpr int kCredit = 3;
  s.worker_ready("A", "a:1", 1, kCredit);
  std::map<std::int64_t, int> leases;
  std::vector<std::int64_t> order;
  std::int64_t requeued = -1;
  while (!s.complete()) {
    const auto given = s.assign();
    ASSERT_FALSE(given.empty()) << "nothing to lease, " << s.counts().pending << " pending";
    commit_leases(given);
    // A window of pending cases and the leases: never the whole study.
    EXPECT_LE(s.cases_held(), kWindow + kCredit);
    bool requeued_now = false;
    for (const auto& a : given) {
      ++leases[a.case_id];
      order.push_back(a.case_id);
      // Case 13 (in the second window) diverges once: it goes back before fresher cases.
      if (a.case_id == 13 && a.attempt == 1) {
        const OutcomeDecision d = s.on_outcome("A", 13, FailureKind::Diverged, 1);
        ASSERT_EQ(d.setback.action, FailureAction::Requeue);
        storage::CaseUpdateBatch batch;
        batch.requeue({13, "diverged", "test"});
        ASSERT_TRUE(db_->apply(batch));
        requeued_now = true;
      } else {
        ASSERT_EQ(s.on_outcome("A", a.case_id, std::nullopt, static_cast<std::uint32_t>(a.attempt)).verdict,
                  OutcomeDecision::Verdict::Record)
            << "case " << a.case_id;
        commit_result(a.case_id);
      }
      s.add_credit("A", 1);
    }
    if (requeued_now) requeued = static_cast<std::int64_t>(order.size());
    for (std::int64_t id : s.release_settled()) EXPECT_EQ(s.find_case(id), nullptr);
  }
  ASSERT_TRUE(s.store_status()) << s.store_status().error().message;
  EXPECT_EQ(s.counts().done, 41);
  EXPECT_EQ(s.counts().pending, 0);
  EXPECT_EQ(s.cases_held(), 0u);  // every case final and released
  ASSERT_EQ(leases.size(), 41u);
  for (const auto& [id, n] : leases) EXPECT_EQ(n, id == 13 ? 2 : 1) << "case " << id;
  // In id order, but for the requeued case: leased again at the next turn, before case 16.
  ASSERT_GT(requeued, 0);
  EXPECT_EQ(order[static_cast<std::size_t>(requeued)], 13);
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (order[k] == 13 || order[k - 1] == 13) continue;
    EXPECT_LT(order[k - 1], order[k]) << "at lease " << k;
  }

  // A result re-sent for a case long final and released is a duplicate, not a refusal, and
  // the database keeps the first.
  EXPECT_EQ(s.find_case(2), nullptr);
  const OutcomeDecision late = s.on_outcome("A", 2, std::nullopt, 1);
  EXPECT_EQ(late.verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_FALSE(late.not_held);
  EXPECT_EQ(s.on_outcome("A", 2, FailureKind::Diverged, 1).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.counts().done, 41);
}

TEST_F(PagingTest, CasesItDoesNotHoldAreDecidedAsWhenItHeldThemAll) {
  TempDir dir;
  const fs::path path = stored_study(dir.path(), 40);
  {
    // A previous coordinator: case 5 diverged once and was requeued (committed), case 30 was
    // leased to b:1 when it stopped, case 7 is done and case 9 failed.
    auto db = storage::StudyDb::open(path.string());
    ASSERT_TRUE(db) << db.error().message;
    ASSERT_TRUE(db->mark_leased({5, 7, 9}, "a:1", 1));
    ASSERT_TRUE(db->mark_leased({30}, "b:1", 1));
    storage::CaseUpdateBatch batch;
    batch.requeue({5, "diverged", "blew up"});
    storage::CaseResult result;
    result.case_id = 7;
    result.metrics.p2p = {0.1, 0.1, 0.1};
    batch.result(result);
    batch.failure({9, "invalid", "refused", std::nan(""), "a:1"});
    ASSERT_TRUE(db->apply(batch));
  }
  open(path);
  CaseScheduler& s = *scheduler_;
  EXPECT_EQ(s.counts().pending, 39);  // case 30's lease is voided: pending
  EXPECT_EQ(s.counts().done, 1);
  EXPECT_EQ(s.counts().failed, 1);
  EXPECT_EQ(s.cases_held(), 1u);  // the stored lease only
  s.worker_ready("A", "a:1", 1, 0);
  s.worker_ready("B", "b:1", 1, 0);

  // Case 5's divergence, re-sent to this coordinator: counted once already, so late.
  const OutcomeDecision resent = s.on_outcome("A", 5, FailureKind::Diverged, 1);
  EXPECT_EQ(resent.verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_FALSE(resent.not_held);
  // A case never leased: nobody holds it.
  EXPECT_TRUE(s.on_outcome("A", 20, std::nullopt, 1).not_held);
  // Final cases, and a case the study does not have: duplicates.
  for (std::int64_t id : {7, 9, 4000}) {
    const OutcomeDecision d = s.on_outcome("A", id, std::nullopt, 1);
    EXPECT_EQ(d.verdict, OutcomeDecision::Verdict::Ignore) << "case " << id;
    EXPECT_FALSE(d.not_held) << "case " << id;
  }
  // The voided lease's worker may still report it; another may not.
  EXPECT_TRUE(s.on_outcome("A", 30, std::nullopt, 1).not_held);
  const OutcomeDecision carried = s.on_outcome("B", 30, std::nullopt, 1);
  EXPECT_EQ(carried.verdict, OutcomeDecision::Verdict::Record);
  EXPECT_FALSE(carried.leased_here);
  EXPECT_EQ(s.cases_held(), 1u);  // none of those questions paged anything in

  // Leasing pages the first window in: case 5 comes with its second attempt, and a second
  // divergence ends it, as the retry rules say of a case held from the start.
  s.add_credit("A", 6);
  const auto given = s.assign();
  ASSERT_EQ(given.size(), 6u);
  std::vector<std::int64_t> ids;
  for (const auto& a : given) ids.push_back(a.case_id);
  EXPECT_EQ(ids, (std::vector<std::int64_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(given[5].attempt, 2);
  EXPECT_EQ(s.on_outcome("A", 5, FailureKind::Diverged, 2).setback.action, FailureAction::Fail);
  EXPECT_EQ(s.find_case(5)->stage, CaseStage::Failed);
  EXPECT_TRUE(s.store_status());
}

}  // namespace
}  // namespace vivfarm::farm_test
