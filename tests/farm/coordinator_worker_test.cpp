// The coordinator and workers in one process, over real ZeroMQ sockets on
// 127.0.0.1, on a real study database, with the real solver on a study of a
// few milliseconds per case.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <thread>

#include <zmq.hpp>

#include "coordinator.hpp"
#include "farm_checks.hpp"
#include "farm_study.hpp"
#include "frame_codec.hpp"
#include "protocol.hpp"
#include "storage/study_front.hpp"
#include "worker.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kStudyTimeout = std::chrono::seconds(120);

// Runs `body` on a thread; the caller waits for it with a bound.
class Runner {
 public:
  template <class F>
  explicit Runner(F body) : future_(std::async(std::launch::async, std::move(body))) {}
  bool finished_within(std::chrono::seconds bound) {
    return future_.wait_for(bound) == std::future_status::ready;
  }
  Status get() { return future_.get(); }

 private:
  std::future<Status> future_;
};

coordinator::CoordinatorConfig local_config(const fs::path& db) {
  coordinator::CoordinatorConfig config;
  config.db_path = db.string();
  config.bind = "tcp://127.0.0.1:*";
  return config;
}

TEST(CoordinatorWorker, WholeStudyRecordsEveryCaseOnceAndKeepsTheExactFront) {
  TempDir dir;
  const fs::path db = dir.path() / "study.db";
  TestStudyOptions options;
  create_study_db(write_test_spec(dir.path(), options), db);

  auto config = local_config(db);
  config.exit_when_done = true;
  config.farewell_ms = 200;  // the one worker hears the end at once
  auto opened = coordinator::Coordinator::open(config);
  ASSERT_TRUE(opened) << opened.error().message;
  coordinator::Coordinator coord = std::move(*opened);
  const std::string endpoint = coord.endpoint();
  EXPECT_NE(endpoint.find("tcp://127.0.0.1:"), std::string::npos);
  EXPECT_EQ(endpoint.find('*'), std::string::npos);  // the actual port, not the wildcard

  std::atomic<bool> stop_coordinator{false}, stop_worker{false};
  Runner coordinator_run([&] { return coord.run(stop_coordinator); });
  auto made = worker::Worker::create({endpoint, 2, 1, "w-test", true, {}});
  ASSERT_TRUE(made) << made.error().message;
  worker::Worker w = std::move(*made);
  Runner worker_run([&] { return w.run(stop_worker); });

  const bool done = coordinator_run.finished_within(kStudyTimeout);
  stop_coordinator = true;
  ASSERT_TRUE(done) << "study did not complete within the bound";
  EXPECT_TRUE(coordinator_run.get());
  const bool worker_done = worker_run.finished_within(std::chrono::seconds(20));
  stop_worker = true;
  ASSERT_TRUE(worker_done) << "worker did not leave after the study completed";
  EXPECT_TRUE(worker_run.get());

  auto reader = storage::StudyDb::open_read_only(db.string());
  ASSERT_TRUE(reader) << reader.error().message;
  auto snapshot = reader->load_snapshot();
  ASSERT_TRUE(snapshot);
  // 6 designs and the baseline, each run once and recorded once.
  const std::size_t cases = static_cast<std::size_t>(options.n_designs) + 1;
  ASSERT_EQ(snapshot->results.size(), cases);
  for (std::size_t i = 0; i < cases; ++i) {
    EXPECT_EQ(snapshot->results[i].case_id, static_cast<std::int64_t>(i));
    EXPECT_EQ(snapshot->results[i].worker, "w-test");
    EXPECT_GT(snapshot->results[i].stats.steps, 0);
  }
  EXPECT_EQ(w.counters().ok, cases);
  EXPECT_EQ(w.counters().cases_received, cases);
  const auto front = storage::rebuild_front(snapshot->cases, snapshot->results);
  const std::set<std::int64_t> expected = brute_force_front(snapshot->cases, snapshot->results);
  const auto ids = front.archive.case_ids();
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()), expected);
  EXPECT_FALSE(expected.empty());
}

}  // namespace
}  // namespace vivfarm::farm_test
