// Exactly-once outcomes, leases and resume on a real study file.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>

#include "storage/study_db.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage {
namespace {

using testing::sample_cases;
using testing::sample_definition;
using testing::sample_result;
using testing::TempDir;

class StudyDbOutcomes : public ::testing::Test {
 protected:
  void SetUp() override {
    path_ = dir_.file("study.db");
    auto db = StudyDb::create(path_, sample_definition(), sample_cases(5), false);
    ASSERT_TRUE(db) << db.error().message;
    db_.emplace(std::move(*db));
  }
  StudyDb& db() { return *db_; }
  CaseRecord fetch(std::int64_t id) {
    auto c = db().load_case(id);
    EXPECT_TRUE(c) << c.error().message;
    return c ? *c : CaseRecord{};
  }

  TempDir dir_;
  std::string path_;
  std::optional<StudyDb> db_;
};

TEST_F(StudyDbOutcomes, FirstResultWinsLaterOnesAreDuplicates) {
  CaseUpdateBatch first;
  first.result(sample_result(3, -1.5, 2.5, {0.1, 0.2, 0.3}));
  auto report = db().apply(first);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->results_recorded, 1);
  EXPECT_EQ(report->outcomes, std::vector<EventOutcome>{EventOutcome::applied});

  // The same case again (a lost worker's late reply, a re-run after resume),
  // with other numbers, and a failure for it: both ignored.
  CaseUpdateBatch late;
  late.result(sample_result(3, -9.0, 9.0, {9, 9, 9}));
  late.failure({3, "diverged", "late divergence", 4.0, "worker-b"});
  report = db().apply(late);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->results_recorded, 0);
  EXPECT_EQ(report->failures_recorded, 0);
  EXPECT_EQ(report->duplicates, 2);
  EXPECT_EQ(report->outcomes, (std::vector<EventOutcome>{EventOutcome::duplicate, EventOutcome::duplicate}));

  auto results = db().load_results();
  ASSERT_TRUE(results);
  ASSERT_EQ(results->size(), 1u);
  const CaseResult& r = (*results)[0];
  EXPECT_EQ(r.case_id, 3);
  EXPECT_EQ(r.metrics.e_drag, -1.5);  // the first result's numbers, bit for bit
  EXPECT_EQ(r.metrics.e_viv, 2.5);
  EXPECT_EQ(r.metrics.p2p, (std::vector<double>{0.1, 0.2, 0.3}));
  EXPECT_EQ(r.stats.steps, 1003);
  EXPECT_EQ(r.stats.dt_s, 1e-4);
  EXPECT_EQ(r.stats.scheme, "rk4");
  EXPECT_EQ(r.worker, "worker-a");
  EXPECT_GT(r.recorded_ms, 1'600'000'000'000);  // stamped "now" (after 2020) when left 0
  EXPECT_EQ(fetch(3).state, CaseState::done);
  EXPECT_TRUE(fetch(3).failure_kind.empty());
}

TEST_F(StudyDbOutcomes, DuplicatesInsideOneBatchAreCaughtToo) {
  CaseUpdateBatch batch;
  batch.result(sample_result(1, 1, 1, {1, 1, 1}));
  batch.result(sample_result(1, 2, 2, {2, 2, 2}));
  batch.result(sample_result(2, 3, 3, {3, 3, 3}));
  auto report = db().apply(batch);
  ASSERT_TRUE(report);
  EXPECT_EQ(report->outcomes, (std::vector<EventOutcome>{EventOutcome::applied, EventOutcome::duplicate,
                                                         EventOutcome::applied}));
  auto results = db().load_results();
  ASSERT_EQ(results->size(), 2u);
  EXPECT_EQ((*results)[0].metrics.e_viv, 1.0);
}

TEST_F(StudyDbOutcomes, FailureIsFinalAndKeepsItsReason) {
  CaseUpdateBatch batch;
  batch.lease({4, "worker-b", 1000});
  batch.failure({4, "diverged", "NaN in node 7, case 4", 3.25, "worker-b"});
  batch.result(sample_result(4, 1, 1, {1, 1, 1}));
  batch.lease({4, "worker-c", 2000});
  auto report = db().apply(batch);
  ASSERT_TRUE(report);
  EXPECT_EQ(report->outcomes, (std::vector<EventOutcome>{EventOutcome::applied, EventOutcome::applied,
                                                         EventOutcome::duplicate, EventOutcome::stale}));
  const CaseRecord c = fetch(4);
  EXPECT_EQ(c.state, CaseState::failed);
  EXPECT_EQ(c.failure_kind, "diverged");
  EXPECT_EQ(c.failure_message, "NaN in node 7, case 4");
  EXPECT_EQ(c.failure_t_s, 3.25);
  EXPECT_EQ(c.failure_worker, "worker-b");
  EXPECT_EQ(c.attempts, 1);  // the stale lease granted no attempt
  EXPECT_TRUE(c.lease_worker.empty());
  EXPECT_TRUE(db().load_results()->empty());
}

TEST_F(StudyDbOutcomes, UnknownCasesAreReportedNotFatal) {
  CaseUpdateBatch batch;
  batch.result(sample_result(42, 1, 1, {1, 1, 1}));
  batch.lease({43, "w", 1});
  batch.result(sample_result(2, 1, 1, {1, 1, 1}));
  auto report = db().apply(batch);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->unknown, 2);
  EXPECT_EQ(report->results_recorded, 1);
  EXPECT_EQ(fetch(2).state, CaseState::done);
}

TEST_F(StudyDbOutcomes, LeasesCountAttemptsAndRequeuesKeepTheReason) {
  ASSERT_TRUE(db().mark_leased({1, 2}, "worker-a", 5000));
  CaseRecord c = fetch(1);
  EXPECT_EQ(c.state, CaseState::leased);
  EXPECT_EQ(c.lease_worker, "worker-a");
  EXPECT_EQ(c.lease_deadline_ms, 5000);
  EXPECT_EQ(c.attempts, 1);

  CaseUpdateBatch batch;
  batch.requeue({1, "worker_lost", "worker-a silent for 15 s"});
  batch.lease({1, "worker-b", 9000});  // handed out again in the same tick
  ASSERT_TRUE(db().apply(batch));
  c = fetch(1);
  EXPECT_EQ(c.state, CaseState::leased);  // events apply in order: requeued, then leased
  EXPECT_EQ(c.lease_worker, "worker-b");
  EXPECT_EQ(c.attempts, 2);
  EXPECT_EQ(c.failure_kind, "worker_lost");
  EXPECT_EQ(c.failure_message, "worker-a silent for 15 s");

  ASSERT_TRUE(db().release_leases({1}));
  c = fetch(1);
  EXPECT_EQ(c.state, CaseState::pending);
  EXPECT_TRUE(c.lease_worker.empty());
  EXPECT_EQ(c.lease_deadline_ms, 0);
  EXPECT_EQ(c.failure_kind, "worker_lost");  // a plain release keeps the last reason

  auto counts = db().state_counts();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->leased, 1);   // case 2
  EXPECT_EQ(counts->pending, 5);  // 0, 1, 3, 4, 5
}

TEST_F(StudyDbOutcomes, ResumeResetsLeasesButNotOutcomes) {
  ASSERT_TRUE(db().mark_leased({0, 1, 2, 3}, "worker-a", 5000));
  CaseUpdateBatch batch;
  batch.result(sample_result(0, 10, 20, {0.5, 0.4, 0.2}));
  batch.failure({1, "invalid", "bad deck", std::nan(""), "worker-a"});
  ASSERT_TRUE(db().apply(batch));
  db_.reset();  // the coordinator goes away with cases 2 and 3 leased

  auto reopened = StudyDb::open(path_);
  ASSERT_TRUE(reopened) << reopened.error().message;
  auto reset = reopened->reset_leases();
  ASSERT_TRUE(reset);
  EXPECT_EQ(*reset, 2);
  auto counts = reopened->state_counts();
  EXPECT_EQ(counts->leased, 0);
  EXPECT_EQ(counts->pending, 4);  // 2, 3, 4, 5
  EXPECT_EQ(counts->done, 1);
  EXPECT_EQ(counts->failed, 1);
  auto c2 = reopened->load_case(2);
  EXPECT_EQ(c2->attempts, 1);  // the interrupted attempt still counts
  EXPECT_TRUE(c2->lease_worker.empty());
  EXPECT_TRUE(std::isnan(reopened->load_case(1)->failure_t_s));
}

TEST(StudyDbDurability, CommittedResultSurvivesKillNine) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(3), false)); }
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child is a coordinator that commits one result, acknowledges it
    // (the byte on the pipe) and is killed before it can close anything.
    auto db = StudyDb::open(path);
    if (!db) ::_exit(10);
    CaseUpdateBatch batch;
    batch.result(testing::sample_result(2, 7.0, 8.0, {0.7, 0.8, 0.9}));
    batch.lease({3, "worker-z", 123});
    if (!db->apply(batch)) ::_exit(11);
    char ack = 'A';
    if (::write(pipe_fds[1], &ack, 1) != 1) ::_exit(12);
    ::kill(::getpid(), SIGKILL);
    ::_exit(13);
  }
  ::close(pipe_fds[1]);
  char ack = 0;
  ASSERT_EQ(::read(pipe_fds[0], &ack, 1), 1);
  ::close(pipe_fds[0]);
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "status " << status;

  {
    // A reader first (`vivfarm status` after a crash): it must recover the
    // WAL left behind by the killed writer on its own.
    auto reader = StudyDb::open_read_only(path);
    ASSERT_TRUE(reader) << reader.error().message;
    auto seen = reader->load_results();
    ASSERT_TRUE(seen) << seen.error().message;
    ASSERT_EQ(seen->size(), 1u);
    EXPECT_EQ((*seen)[0].metrics.e_viv, 8.0);
  }
  auto db = StudyDb::open(path);  // the lock died with the child
  ASSERT_TRUE(db) << db.error().message;
  auto results = db->load_results();
  ASSERT_TRUE(results);
  ASSERT_EQ(results->size(), 1u);
  EXPECT_EQ((*results)[0].case_id, 2);
  EXPECT_EQ((*results)[0].metrics.p2p[2], 0.9);
  EXPECT_EQ(db->load_case(3)->state, CaseState::leased);
  EXPECT_EQ(*db->reset_leases(), 1);
}

}  // namespace
}  // namespace vivfarm::storage
