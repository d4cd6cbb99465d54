// Readers beside the writer (WAL): never blocked, always a consistent view.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <atomic>
#include <set>
#include <thread>

#include "storage/study_db.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage {
namespace {

using testing::sample_cases;
using testing::sample_definition;
using testing::sample_result;
using testing::TempDir;

// Every done case has exactly one result and every result belongs to a done
// case: true of any committed state, false of a view torn between two commits.
void expect_consistent(const StudySnapshot& s) {
  std::set<std::int64_t> done;
  for (const auto& c : s.cases) {
    if (c.state == CaseState::done) done.insert(c.definition.id);
  }
  std::set<std::int64_t> with_result;
  for (const auto& r : s.results) with_result.insert(r.case_id);
  EXPECT_EQ(done, with_result);
}

TEST(StudyDbReaders, ReaderSeesLastCommitWhileAWriterHoldsAnOpenTransaction) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  constexpr int kDesigns = 3000;
  { ASSERT_TRUE(StudyDb::create(path, sample_definition(), sample_cases(kDesigns), false)); }

  // A raw writer with a tiny page cache: its uncommitted pages spill to disk
  // mid-transaction. With a rollback journal that spill takes an EXCLUSIVE
  // lock and readers would get "database is locked"; in WAL they go on.
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(path.c_str(), &writer), SQLITE_OK);
  auto exec = [&](const std::string& sql) {
    char* err = nullptr;
    int rc = sqlite3_exec(writer, sql.c_str(), nullptr, nullptr, &err);
    EXPECT_EQ(rc, SQLITE_OK) << sql << ": " << (err ? err : "");
    sqlite3_free(err);
  };
  exec("PRAGMA cache_size = 2");
  exec("BEGIN IMMEDIATE");
  exec("UPDATE cases SET state = 'done'");
  exec(
      "INSERT INTO results (case_id, p2p_json, steps, scheme, worker, recorded_ms) "
      "SELECT id, '[0.1, 0.2, 0.3]', 1, 'rk4', 'raw', 0 FROM cases");

  auto reader = StudyDb::open_read_only(path);
  ASSERT_TRUE(reader) << reader.error().message;
  auto during = reader->load_snapshot();
  ASSERT_TRUE(during) << during.error().message;
  EXPECT_EQ(during->cases.size(), static_cast<std::size_t>(kDesigns + 1));
  EXPECT_TRUE(during->results.empty());
  auto counts = reader->state_counts();
  ASSERT_TRUE(counts) << counts.error().message;
  EXPECT_EQ(counts->pending, kDesigns + 1);

  exec("COMMIT");
  sqlite3_close(writer);
  auto after = reader->load_snapshot();
  ASSERT_TRUE(after) << after.error().message;
  EXPECT_EQ(after->results.size(), static_cast<std::size_t>(kDesigns + 1));
  expect_consistent(*after);
}

TEST(StudyDbReaders, SnapshotsStayConsistentWhileTheWriterCommits) {
  TempDir dir;
  const std::string path = dir.file("study.db");
  constexpr int kDesigns = 4000;
  auto created = StudyDb::create(path, sample_definition(), sample_cases(kDesigns), false);
  ASSERT_TRUE(created) << created.error().message;
  StudyDb writer = std::move(*created);
  auto reader = StudyDb::open_read_only(path);
  ASSERT_TRUE(reader) << reader.error().message;

  std::atomic<bool> writing{true};
  std::thread coordinator([&] {
    for (int first = 0; first <= kDesigns; first += 20) {
      CaseUpdateBatch batch;
      for (int id = first; id < first + 20 && id <= kDesigns; ++id) {
        batch.lease({id, "w", 1});
        batch.result(sample_result(id, id, id, {1, 2, 3}));
      }
      auto report = writer.apply(batch);
      EXPECT_TRUE(report) << report.error().message;
    }
    writing = false;
  });
  int snapshots = 0;
  std::size_t last_results = 0;
  while (writing || snapshots == 0) {
    auto s = reader->load_snapshot();
    ASSERT_TRUE(s) << s.error().message;
    expect_consistent(*s);
    EXPECT_GE(s->results.size(), last_results);  // committed results never go away
    last_results = s->results.size();
    ++snapshots;
  }
  coordinator.join();
  auto final_view = reader->load_snapshot();
  ASSERT_TRUE(final_view);
  EXPECT_EQ(final_view->results.size(), static_cast<std::size_t>(kDesigns + 1));
  expect_consistent(*final_view);
}

}  // namespace
}  // namespace vivfarm::storage
