// The coordinator's scheduling and lease rules, driven by a hand-stepped
// clock: no sockets, no database.
#include <gtest/gtest.h>

#include "coordinator/case_scheduler.hpp"

namespace vivfarm::coordinator {
namespace {

class SchedulerTest : public ::testing::Test {
 protected:
  SchedulerTest() {
    policy_.peer_timeout_ms = 2000;
    policy_.lease_duration_ms = 10000;
  }

  CaseScheduler make(int cases) {
    CaseScheduler scheduler(policy_, [this] { return now_; });
    for (int id = 0; id < cases; ++id) scheduler.add_case(id, {});
    return scheduler;
  }

  SchedulingPolicy policy_;
  TimeMs now_ = 1000;
};

TEST_F(SchedulerTest, BaselineGoesFirstAndWorkersTakeTurns) {
  CaseScheduler s = make(5);
  s.worker_ready("A", "a:1", 2, 2);
  s.worker_ready("B", "b:1", 2, 2);
  auto given = s.assign();
  // Two workers with two credits each, turns alternate: 0->A, 1->B, 2->A, 3->B.
  ASSERT_EQ(given.size(), 4u);
  EXPECT_EQ(given[0].case_id, 0);
  EXPECT_EQ(given[0].worker, "A");
  EXPECT_EQ(given[1].worker, "B");
  EXPECT_EQ(given[2].worker, "A");
  EXPECT_EQ(given[3].case_id, 3);
  EXPECT_EQ(given[3].worker, "B");
  EXPECT_EQ(given[0].attempt, 1);
  EXPECT_EQ(given[0].deadline, now_ + policy_.lease_duration_ms);
  EXPECT_TRUE(s.assign().empty());  // no credit left
  EXPECT_EQ(s.counts().leased, 4);
  EXPECT_EQ(s.counts().pending, 1);

  s.add_credit("B", 1);
  auto more = s.assign();
  ASSERT_EQ(more.size(), 1u);
  EXPECT_EQ(more[0].case_id, 4);
  EXPECT_EQ(more[0].worker, "B");
}

TEST_F(SchedulerTest, AFailureReSentForTheSameAttemptCountsOnce) {
  // A worker re-sends an outcome it has no acknowledgement for (after a Rejoin, say). With
  // the default same-failure limit of 2, counting the copy would fail the case for good
  // after a single divergence.
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 1u);
  const auto attempt = static_cast<std::uint32_t>(given[0].attempt);
  EXPECT_EQ(s.on_outcome("A", 0, FailureKind::Diverged, attempt).setback.action, FailureAction::Requeue);
  EXPECT_EQ(s.on_outcome("A", 0, FailureKind::Diverged, attempt).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.find_case(0)->stage, CaseStage::Pending);
  // The next attempt's failure is a second one, and the limit is reached.
  s.add_credit("A", 1);
  auto again = s.assign();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].attempt, 2);
  EXPECT_EQ(s.on_outcome("A", 0, FailureKind::Diverged, 2).setback.action, FailureAction::Fail);
  EXPECT_EQ(s.find_case(0)->stage, CaseStage::Failed);
}

TEST_F(SchedulerTest, ResultIsRecordedOnceLateAndDuplicateChangeNothing) {
  CaseScheduler s = make(2);
  s.worker_ready("A", "a:1", 1, 1);
  ASSERT_EQ(s.assign().size(), 1u);
  EXPECT_EQ(s.on_outcome("A", 0, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Record);
  EXPECT_EQ(s.on_outcome("A", 0, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.on_outcome("A", 0, FailureKind::Diverged, 1).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.on_outcome("A", 99, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.counts().done, 1);
  EXPECT_EQ(s.find_case(0)->stage, CaseStage::Done);
  EXPECT_TRUE(s.roster().find("A")->leases.empty());
}

TEST_F(SchedulerTest, SilentWorkerIsDroppedAfterIntervalTimesLivenessAndItsCasesRequeued) {
  CaseScheduler s = make(3);
  s.worker_ready("A", "a:1", 2, 2);
  s.worker_ready("B", "b:1", 1, 0);
  ASSERT_EQ(s.assign().size(), 2u);  // 0 and 1 to A
  s.case_started("A", 0, 1);         // case 1 waits in A's prefetch
  now_ += policy_.peer_timeout_ms;   // exactly at the limit: still alive
  s.heard_from("B");
  auto none = s.expire();
  EXPECT_TRUE(none.dropped.empty());
  now_ += 1;
  auto expiry = s.expire();
  ASSERT_EQ(expiry.dropped.size(), 1u);
  EXPECT_EQ(expiry.dropped[0], "A");
  ASSERT_EQ(expiry.setbacks.size(), 2u);
  EXPECT_EQ(expiry.setbacks[0].kind, FailureKind::WorkerLost);
  EXPECT_EQ(expiry.setbacks[0].action, FailureAction::Requeue);
  EXPECT_EQ(expiry.setbacks[0].worker_name, "a:1");
  // The case it was running is charged; the one it had not begun goes back uncharged.
  EXPECT_TRUE(expiry.setbacks[0].charged);
  EXPECT_EQ(expiry.setbacks[1].action, FailureAction::Requeue);
  EXPECT_FALSE(expiry.setbacks[1].charged);
  EXPECT_EQ(s.find_case(0)->failures[static_cast<std::size_t>(FailureKind::WorkerLost)], 1);
  EXPECT_EQ(s.find_case(1)->failures[static_cast<std::size_t>(FailureKind::WorkerLost)], 0);
  EXPECT_FALSE(s.knows("A"));
  EXPECT_EQ(s.counts().pending, 3);
  EXPECT_EQ(s.retries(), 2);

  s.add_credit("B", 1);
  auto again = s.assign();
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].case_id, 0);  // the baseline again first
  EXPECT_EQ(again[0].attempt, 2);
}

TEST_F(SchedulerTest, CaseLostWithItsWorkerIsRetriedUpToTheLimit) {
  CaseScheduler s = make(1);
  for (int loss = 1; loss <= policy_.worker_loss_limit; ++loss) {
    WorkerId id = "W";
    id += std::to_string(loss);  // (not "W" + ...: GCC 12 warns -Wrestrict on it, falsely)
    s.worker_ready(id, id, 1, 1);
    auto given = s.assign();
    ASSERT_EQ(given.size(), 1u) << "loss " << loss;
    s.case_started(id, 0, static_cast<std::uint32_t>(given[0].attempt));
    now_ += policy_.peer_timeout_ms + 1;
    auto expiry = s.expire();
    ASSERT_EQ(expiry.setbacks.size(), 1u);
    const FailureAction expected =
        loss < policy_.worker_loss_limit ? FailureAction::Requeue : FailureAction::Fail;
    EXPECT_EQ(expiry.setbacks[0].action, expected) << "loss " << loss;
  }
  EXPECT_EQ(s.counts().failed, 1);
  EXPECT_TRUE(s.complete());
}

TEST_F(SchedulerTest, SameFailureTwiceEndsTheCaseDifferentFailuresDoNot) {
  CaseScheduler s = make(2);
  s.worker_ready("A", "a:1", 1, 1);
  auto run_once = [&](std::int64_t expect_case, FailureKind kind) {
    auto given = s.assign();
    EXPECT_EQ(given.size(), 1u);
    EXPECT_EQ(given.empty() ? -1 : given[0].case_id, expect_case);
    s.add_credit("A", 1);
    return s
        .on_outcome("A", expect_case, kind, given.empty() ? 0u : static_cast<std::uint32_t>(given[0].attempt))
        .setback.action;
  };
  EXPECT_EQ(run_once(0, FailureKind::Diverged), FailureAction::Requeue);
  EXPECT_EQ(run_once(0, FailureKind::Invalid), FailureAction::Requeue);
  EXPECT_EQ(run_once(0, FailureKind::Diverged), FailureAction::Fail);
  EXPECT_EQ(s.find_case(0)->stage, CaseStage::Failed);
  EXPECT_EQ(s.find_case(0)->attempts, 3);
  // Case 1 is next and untouched by case 0's history.
  EXPECT_EQ(run_once(1, FailureKind::Invalid), FailureAction::Requeue);
  EXPECT_EQ(run_once(1, FailureKind::Invalid), FailureAction::Fail);
  EXPECT_EQ(s.counts().failed, 2);
  EXPECT_TRUE(s.complete());
}

TEST_F(SchedulerTest, AttemptLimitEndsACaseWhateverTheMixOfReasons) {
  policy_.attempt_limit = 3;
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  const FailureKind kinds[] = {FailureKind::Diverged, FailureKind::Invalid, FailureKind::Timeout};
  FailureAction last = FailureAction::Ignore;
  for (FailureKind kind : kinds) {
    auto given = s.assign();
    ASSERT_EQ(given.size(), 1u);
    s.add_credit("A", 1);
    last = s.on_outcome("A", 0, kind, static_cast<std::uint32_t>(given[0].attempt)).setback.action;
  }
  EXPECT_EQ(last, FailureAction::Fail);  // third lease reached attempt_limit = 3
}

TEST_F(SchedulerTest, LeaseRunsOutAtItsDeadline) {
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  ASSERT_EQ(s.assign().size(), 1u);
  now_ += policy_.lease_duration_ms - 1;
  s.heard_from("A");
  EXPECT_TRUE(s.expire().setbacks.empty());
  now_ += 1;
  s.heard_from("A");
  auto expiry = s.expire();
  EXPECT_TRUE(expiry.dropped.empty());
  ASSERT_EQ(expiry.setbacks.size(), 1u);
  EXPECT_EQ(expiry.setbacks[0].kind, FailureKind::Timeout);
  EXPECT_EQ(expiry.setbacks[0].action, FailureAction::Requeue);
  EXPECT_TRUE(s.roster().find("A")->leases.empty());
}

TEST_F(SchedulerTest, ResultFromATakenBackWorkerIsRefusedAndTheNewHolderKeepsItsLease) {
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  ASSERT_EQ(s.assign().size(), 1u);
  now_ += policy_.peer_timeout_ms + 1;
  s.worker_ready("B", "b:1", 1, 1);
  ASSERT_EQ(s.expire().dropped.size(), 1u);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 1u);
  EXPECT_EQ(given[0].worker, "B");
  // A reconnected under a new routing id and delivers its result of attempt 1 first: late.
  s.worker_ready("A2", "a:1", 1, 0);
  const OutcomeDecision late = s.on_outcome("A2", 0, std::nullopt, 1);
  EXPECT_EQ(late.verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_FALSE(late.not_held);  // an earlier attempt: late, not forged
  EXPECT_EQ(s.find_case(0)->holder, "B");
  EXPECT_EQ(s.on_outcome("B", 0, std::nullopt, 2).verdict, OutcomeDecision::Verdict::Record);
  EXPECT_EQ(s.counts().done, 1);
}

TEST_F(SchedulerTest, FailureFromAFormerHolderIsNotCountedAndLeavesTheCurrentLease) {
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  ASSERT_EQ(s.assign().size(), 1u);
  now_ += policy_.peer_timeout_ms + 1;
  s.worker_ready("B", "b:1", 1, 1);
  s.expire();
  ASSERT_EQ(s.assign().size(), 1u);
  auto late = s.on_outcome("A2", 0, FailureKind::Diverged, 1);
  EXPECT_EQ(late.verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.find_case(0)->stage, CaseStage::Leased);
  EXPECT_EQ(s.find_case(0)->holder, "B");
  // B diverges: its first divergence, so the case is run again.
  EXPECT_EQ(s.on_outcome("B", 0, FailureKind::Diverged, 2).setback.action, FailureAction::Requeue);
}

TEST_F(SchedulerTest, ResumeKeepsFinalCasesVoidsLeasesAndRemembersTheLastFailure) {
  CaseScheduler s(policy_, [this] { return now_; });
  s.add_case(0, {CaseStage::Done, 1, std::nullopt, {}});
  s.add_case(1, {CaseStage::Leased, 2, std::nullopt, {}});
  s.add_case(2, {CaseStage::Pending, 1, FailureKind::Diverged, {}});
  s.add_case(3, {CaseStage::Failed, 2, FailureKind::Invalid, {}});
  EXPECT_EQ(s.counts().done, 1);
  EXPECT_EQ(s.counts().pending, 2);
  EXPECT_EQ(s.counts().leased, 0);
  EXPECT_EQ(s.counts().failed, 1);
  s.worker_ready("A", "a:1", 2, 2);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 2u);
  EXPECT_EQ(given[0].case_id, 1);
  EXPECT_EQ(given[0].attempt, 3);  // two stored leases before this one
  EXPECT_EQ(given[1].case_id, 2);
  // Case 2 diverged once before the restart: once more ends it.
  const OutcomeDecision second = s.on_outcome("A", 2, FailureKind::Diverged, 2);
  EXPECT_EQ(second.setback.action, FailureAction::Fail);
  EXPECT_TRUE(second.leased_here);
}

TEST_F(SchedulerTest, AFailureReSentToARestartedCoordinatorCountsOnce) {
  // Case 2 was stored pending after its first lease failed (diverged): that failure is
  // counted. Its worker, not acknowledged before the crash, sends it again for attempt 1.
  CaseScheduler s(policy_, [this] { return now_; });
  s.add_case(0, {CaseStage::Done, 1, std::nullopt, {}});
  s.add_case(2, {CaseStage::Pending, 1, FailureKind::Diverged, {}});
  s.worker_ready("A", "a:1", 1, 1);
  EXPECT_EQ(s.on_outcome("A", 2, FailureKind::Diverged, 1).verdict, OutcomeDecision::Verdict::Ignore);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 1u);
  EXPECT_EQ(given[0].attempt, 2);
  // The second real divergence is the limit's second (same_failure_limit 2).
  EXPECT_EQ(s.on_outcome("A", 2, FailureKind::Diverged, 2).setback.action, FailureAction::Fail);
}

TEST_F(SchedulerTest, AFailureOfALeaseThatWasNeverCommittedCounts) {
  // Case 2 diverged at attempt 1 (committed) and was stored leased as attempt 2 when the
  // coordinator stopped (the coordinator reads the stages before it voids the leases): the
  // failure of attempt 2 that its worker now sends is new, and the second of the limit.
  CaseScheduler s(policy_, [this] { return now_; });
  s.add_case(0, {CaseStage::Done, 1, std::nullopt, {}});
  s.add_case(2, {CaseStage::Leased, 2, FailureKind::Diverged, "a:1"});
  s.worker_ready("A", "a:1", 1, 1);
  EXPECT_EQ(s.on_outcome("A", 2, FailureKind::Diverged, 2).setback.action, FailureAction::Fail);
}

TEST_F(SchedulerTest, AnOutcomeReSentFromBeforeARestartIsRecordedButNotLeasedHere) {
  // The stored lease of case 1 was voided; its worker's result arrives before any new lease.
  CaseScheduler s(policy_, [this] { return now_; });
  s.add_case(0, {CaseStage::Done, 1, std::nullopt, {}});
  s.add_case(1, {CaseStage::Leased, 1, std::nullopt, "a:1"});
  s.add_case(2, {CaseStage::Leased, 1, std::nullopt, "a:1"});
  s.worker_ready("A", "a:1", 1, 0);
  s.worker_ready("F", "f:1", 1, 0);
  // Another name, or another attempt, is not the voided lease's worker.
  EXPECT_TRUE(s.on_outcome("F", 1, std::nullopt, 1).not_held);
  EXPECT_TRUE(s.on_outcome("A", 1, std::nullopt, 2).not_held);
  const OutcomeDecision carried = s.on_outcome("A", 1, std::nullopt, 1);
  EXPECT_EQ(carried.verdict, OutcomeDecision::Verdict::Record);
  EXPECT_FALSE(carried.leased_here);
  // Once the case is leased again, the voided lease no longer counts: its outcome is late.
  s.add_credit("F", 1);
  ASSERT_EQ(s.assign().size(), 1u);
  const OutcomeDecision late = s.on_outcome("A", 2, std::nullopt, 1);
  EXPECT_EQ(late.verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_FALSE(late.not_held);
  EXPECT_EQ(s.find_case(2)->holder, "F");
}

TEST_F(SchedulerTest, AnOutcomeIsTakenOnlyFromTheHolderOfThatLease) {
  CaseScheduler s = make(3);
  s.worker_ready("A", "a:1", 1, 1);
  s.worker_ready("F", "f:1", 1, 0);  // registered, but given nothing
  auto given = s.assign();
  ASSERT_EQ(given.size(), 1u);
  // A case it was never given, a case another holds, and its own case under another attempt.
  EXPECT_TRUE(s.on_outcome("F", 2, std::nullopt, 1).not_held);
  EXPECT_TRUE(s.on_outcome("F", 0, std::nullopt, 1).not_held);
  EXPECT_TRUE(s.on_outcome("F", 2, FailureKind::Diverged, 1).not_held);
  EXPECT_TRUE(s.on_outcome("F", 2, FailureKind::Diverged, 2).not_held);
  EXPECT_TRUE(s.on_outcome("A", 0, std::nullopt, 2).not_held);
  EXPECT_EQ(s.counts().done, 0);
  EXPECT_EQ(s.counts().failed, 0);
  EXPECT_EQ(s.find_case(2)->failures[static_cast<std::size_t>(FailureKind::Diverged)], 0);
  EXPECT_EQ(s.on_outcome("A", 0, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Record);
}

TEST_F(SchedulerTest, PrefetchedCasesOfALostWorkerGoBackUnchargedWhateverTheLosses) {
  // A worker with a deep prefetch holds every case and runs one: lost twelve times (four times
  // the loss limit), it charges only the case it was running when it said so; and a peer that
  // takes cases and never says it began one charges nothing, however often it comes back.
  CaseScheduler s = make(20);
  for (int loss = 1; loss <= 12; ++loss) {
    WorkerId id = "P";
    id += std::to_string(loss);
    s.worker_ready(id, id, 1, 100);
    auto given = s.assign();
    ASSERT_EQ(given.size(), 20u);
    if (loss <= 2) s.case_started(id, 0, static_cast<std::uint32_t>(given[0].attempt));
    now_ += policy_.peer_timeout_ms + 1;
    auto expiry = s.expire();
    ASSERT_EQ(expiry.setbacks.size(), 20u);
  }
  EXPECT_EQ(s.counts().failed, 0);
  EXPECT_EQ(s.counts().pending, 20);
  EXPECT_EQ(s.find_case(0)->failures[static_cast<std::size_t>(FailureKind::WorkerLost)], 2);
  EXPECT_EQ(s.find_case(5)->failures[static_cast<std::size_t>(FailureKind::WorkerLost)], 0);
}

TEST_F(SchedulerTest, AWorkerCountsAsRunningNoMoreCasesThanItHasThreads) {
  CaseScheduler s = make(10);
  s.worker_ready("A", "a:1", 2, 10);  // two threads
  auto given = s.assign();
  ASSERT_EQ(given.size(), 10u);
  for (const Assignment& a : given) s.case_started("A", a.case_id, static_cast<std::uint32_t>(a.attempt));
  s.case_started("B", 0, 1);  // not its lease: nothing
  now_ += policy_.peer_timeout_ms + 1;
  int charged = 0;
  for (const CaseSetback& setback : s.expire().setbacks) charged += setback.charged ? 1 : 0;
  EXPECT_EQ(charged, 2);
}

TEST_F(SchedulerTest, AWorkerThatReconnectsKeepsItsCasesOnTheNewConnection) {
  CaseScheduler s = make(3);
  s.worker_ready("A", "a:1", 1, 2, 77);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 2u);
  s.case_started("A", 0, 1);
  // Its new connection announces the same instance before the old one is found silent.
  now_ += policy_.peer_timeout_ms / 2;
  EXPECT_EQ(s.worker_ready("A2", "a:1", 1, 0, 77), 2u);
  EXPECT_FALSE(s.knows("A"));
  EXPECT_EQ(s.find_case(0)->holder, "A2");
  EXPECT_TRUE(s.find_case(0)->started);
  EXPECT_EQ(s.roster().find("A2")->leases.size(), 2u);
  // Another process of the same name is another worker: it takes nothing over.
  EXPECT_EQ(s.worker_ready("X", "a:1", 1, 0, 78), 0u);
  EXPECT_EQ(s.on_outcome("A2", 0, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Record);
  now_ += policy_.peer_timeout_ms;
  s.heard_from("A2");
  s.heard_from("X");
  EXPECT_TRUE(s.expire().setbacks.empty());
  EXPECT_EQ(s.find_case(1)->holder, "A2");
}

TEST_F(SchedulerTest, TimeTheCoordinatorWasNotListeningIsNoWorkersSilence) {
  CaseScheduler s = make(1);
  s.worker_ready("A", "a:1", 1, 1);
  ASSERT_EQ(s.assign().size(), 1u);
  now_ += 5 * policy_.peer_timeout_ms;  // the coordinator was stopped this long
  s.excuse_silence(5 * policy_.peer_timeout_ms);
  EXPECT_TRUE(s.expire().dropped.empty());
  now_ += policy_.peer_timeout_ms + 1;  // and then the worker is silent while it listens
  EXPECT_EQ(s.expire().dropped.size(), 1u);
}

TEST_F(SchedulerTest, AWorkerDroppedAsSilentMayStillReportItsLeaseUntilTheCaseIsLeasedAgain) {
  CaseScheduler s = make(2);
  s.worker_ready("A", "a:1", 1, 2);
  ASSERT_EQ(s.assign().size(), 2u);
  s.case_started("A", 0, 1);
  now_ += policy_.peer_timeout_ms + 1;
  ASSERT_EQ(s.expire().setbacks.size(), 2u);
  // It comes back on a new connection (a new instance: say it restarted) with its outcomes:
  // case 0's divergence is counted once, beside the loss it was charged; case 1's result is taken.
  s.worker_ready("A2", "a:1", 1, 0);
  const OutcomeDecision diverged = s.on_outcome("A2", 0, FailureKind::Diverged, 1);
  EXPECT_EQ(diverged.verdict, OutcomeDecision::Verdict::Ignore);  // the lease's loss was its failure
  EXPECT_EQ(s.on_outcome("A2", 1, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Record);
  // Once a case is leased again, the old lease is late.
  s.worker_ready("B", "b:1", 1, 1);
  auto given = s.assign();
  ASSERT_EQ(given.size(), 1u);
  EXPECT_EQ(given[0].case_id, 0);
  EXPECT_EQ(s.on_outcome("A2", 0, std::nullopt, 1).verdict, OutcomeDecision::Verdict::Ignore);
  EXPECT_EQ(s.find_case(0)->holder, "B");
}

}  // namespace
}  // namespace vivfarm::coordinator
