// The coordinator and workers in one process, over real ZeroMQ sockets on
// 127.0.0.1, on a real study database, with the real solver on a study of a
// few milliseconds per case.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <string>

#include <zmq.hpp>

#include "coordinator/coordinator.hpp"
#include "coordinator/status_client.hpp"
#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "results/study_front.hpp"
#include "tests/farm/farm_checks.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/support/wait_for.hpp"
#include "worker/worker.hpp"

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
  auto made = worker::Worker::create({endpoint, 2, 1, "w-test", true, {}, {}, {}});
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
  const auto front =
      results::rebuild_front(snapshot->cases, snapshot->results, snapshot->definition.objective_names.size());
  const std::set<std::int64_t> expected = brute_force_front(snapshot->cases, snapshot->results);
  const auto ids = front.archive.case_ids();
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()), expected);
  EXPECT_FALSE(expected.empty());
}

// An IPv6 endpoint (tcp://[::1]:PORT) serves a study and answers status: ZeroMQ takes one
// only on sockets with IPV6 set, so the bind failed with "No such device" and a worker
// retried for ever.
TEST(CoordinatorWorker, AStudyRunsOverIPv6) {
  if (file_text("/proc/net/if_inet6").find("00000000000000000000000000000001") == std::string::npos)
    GTEST_SKIP() << "this machine has no IPv6 loopback (::1)";
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  auto config = local_config(db);
  config.bind = "tcp://[::1]:*";
  config.exit_when_done = true;
  config.farewell_ms = 200;
  auto opened = coordinator::Coordinator::open(config);
  ASSERT_TRUE(opened) << opened.error().message;
  coordinator::Coordinator coord = std::move(*opened);
  const std::string endpoint = coord.endpoint();
  EXPECT_EQ(endpoint.rfind("tcp://[::1]:", 0), 0u) << endpoint;
  std::atomic<bool> stop_coordinator{false}, stop_worker{false};
  Runner coordinator_run([&] { return coord.run(stop_coordinator); });
  auto status = coordinator::request_live_status(endpoint, std::chrono::milliseconds(5000));
  ASSERT_TRUE(status) << status.error().message;
  EXPECT_EQ(status->cases_total(), 3u);  // the baseline and 2 designs
  auto made = worker::Worker::create({endpoint, 1, 1, "w-ipv6", true, {}, {}, {}});
  ASSERT_TRUE(made) << made.error().message;
  worker::Worker w = std::move(*made);
  Runner worker_run([&] { return w.run(stop_worker); });
  const bool done = coordinator_run.finished_within(kStudyTimeout);
  stop_coordinator = true;
  ASSERT_TRUE(done) << "study did not complete over IPv6 within the bound";
  EXPECT_TRUE(coordinator_run.get());
  const bool worker_done = worker_run.finished_within(std::chrono::seconds(20));
  stop_worker = true;
  ASSERT_TRUE(worker_done);
  EXPECT_EQ(w.counters().ok, 3u);
}

TEST(CoordinatorWorker, ABindToAHostNameSaysWhatABindTakes) {
  // libzmq reads the host of a bind as an interface name: "localhost" fails with ENODEV,
  // "No such device", which alone does not tell a user what to write instead.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  auto config = local_config(db);
  config.bind = "tcp://localhost:*";
  auto opened = coordinator::Coordinator::open(config);
  ASSERT_FALSE(opened);
  EXPECT_NE(opened.error().message.find("not a host name"), std::string::npos) << opened.error().message;
}

// --case-wall-limit 0 means no limit: a lease is then never taken back for time (it was the
// default's 3600 s + 30 s, so a case of more than an hour failed as timeout). A limit beyond
// 1e9 s is refused (its lease in ms overflowed).
TEST(CoordinatorWorker, WithoutAWallLimitALeaseHasNoDeadlineToSpeakOf) {
  TempDir dir;
  const fs::path db = dir.path() / "study.db";
  TestStudyOptions options;
  options.n_designs = 2;
  options.t_end = 2.0;  // a few tenths of a second a case: long enough to see its lease
  create_study_db(write_test_spec(dir.path(), options), db);
  auto config = local_config(db);
  config.case_wall_limit_s = 1e17;
  ASSERT_FALSE(coordinator::Coordinator::open(config));
  config.case_wall_limit_s = 0;
  config.exit_when_done = true;
  config.farewell_ms = 200;
  auto opened = coordinator::Coordinator::open(config);
  ASSERT_TRUE(opened) << opened.error().message;
  coordinator::Coordinator coord = std::move(*opened);
  std::atomic<bool> stop_coordinator{false}, stop_worker{false};
  Runner coordinator_run([&] { return coord.run(stop_coordinator); });
  auto made = worker::Worker::create({coord.endpoint(), 1, 1, "w-nolimit", true, {}, {}, {}});
  ASSERT_TRUE(made) << made.error().message;
  worker::Worker w = std::move(*made);
  Runner worker_run([&] { return w.run(stop_worker); });

  std::int64_t seen_deadline = 0;
  std::string unreadable;  // why the database could not be read; the wait stops on it
  ASSERT_TRUE(test_support::wait_for(
      "a case leased",
      [&] {
        auto reader = storage::StudyDb::open_read_only(db.string());
        if (!reader) {
          unreadable = reader.error().message;
          return true;
        }
        auto cases = reader->load_cases();
        if (!cases) {
          unreadable = cases.error().message;
          return true;
        }
        for (const auto& c : *cases)
          if (c.state == storage::CaseState::leased) seen_deadline = c.lease_deadline_ms;
        return seen_deadline != 0;
      },
      std::chrono::seconds(60)));
  ASSERT_EQ(unreadable, "");
  const std::int64_t now_ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                                  std::chrono::system_clock::now().time_since_epoch())
                                  .count();
  // Beyond 1e9 s from now (the largest limit one can give); the default would be 3630 s.
  EXPECT_GT(seen_deadline - now_ms, std::int64_t{1000} * 1'000'000'000);
  EXPECT_TRUE(coordinator_run.finished_within(kStudyTimeout));
  stop_coordinator = true;
  stop_worker = true;
  EXPECT_TRUE(coordinator_run.get());
  ASSERT_TRUE(worker_run.finished_within(std::chrono::seconds(20)));
  EXPECT_TRUE(worker_run.get());
}

TEST(CoordinatorWorker, WithATokenOnlyAWorkerThatPresentsItGivesOutcomes) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  auto config = local_config(db);
  config.token = "s3cret";
  config.exit_when_done = true;
  config.farewell_ms = 200;
  auto opened = coordinator::Coordinator::open(config);
  ASSERT_TRUE(opened) << opened.error().message;
  coordinator::Coordinator coord = std::move(*opened);
  const std::string endpoint = coord.endpoint();
  std::atomic<bool> stop_coordinator{false}, stop_worker{false};
  Runner coordinator_run([&] { return coord.run(stop_coordinator); });

  // Workers with a wrong token, and with none, are refused and stop with an error.
  for (const std::string& token : {std::string("guess"), std::string()}) {
    auto made = worker::Worker::create({endpoint, 1, 1, "w-" + token, false, {}, token, {}});
    ASSERT_TRUE(made) << made.error().message;
    worker::Worker w = std::move(*made);
    Runner refused([&] { return w.run(stop_worker); });
    ASSERT_TRUE(refused.finished_within(std::chrono::seconds(20)));
    const Status st = refused.get();
    ASSERT_FALSE(st);
    EXPECT_NE(st.error().message.find(token.empty() ? "needs the study's token" : "wrong token"),
              std::string::npos)
        << st.error().message;
    EXPECT_EQ(w.counters().cases_received, 0u);
  }

  // An outcome from a peer that never gave the token is not taken, whatever it claims.
  auto live = coordinator::request_live_status(endpoint, std::chrono::seconds(5));
  ASSERT_TRUE(live) << live.error().message;
  zmq::context_t context(1);
  zmq::socket_t forger(context, zmq::socket_type::dealer);
  forger.set(zmq::sockopt::linger, 0);
  forger.connect(endpoint);
  wire::Envelope forged = proto::make_envelope();
  wire::CaseOutcome* outcome = forged.mutable_outcome();
  outcome->set_study_key(live->study_key());
  outcome->set_case_id(1);
  outcome->set_attempt(1);
  outcome->set_kind(wire::OUTCOME_OK);
  for (int k = 0; k < 3; ++k) outcome->mutable_metrics()->add_p2p(0.0);  // a perfect, made-up design
  const std::string payload = proto::encode_frame(forged);
  forger.send(zmq::buffer(payload), zmq::send_flags::none);
  zmq::message_t reply;
  forger.set(zmq::sockopt::rcvtimeo, 5000);
  ASSERT_TRUE(forger.recv(reply));
  const proto::DecodedFrame answer =
      proto::decode_frame(std::string_view(static_cast<const char*>(reply.data()), reply.size()));
  ASSERT_TRUE(answer.ok());
  EXPECT_TRUE(answer.envelope.has_rejoin()) << "asked to rejoin, not acknowledged";

  // The worker with the token runs the whole study; every result is its own.
  auto made = worker::Worker::create({endpoint, 1, 1, "w-good", true, {}, "s3cret", {}});
  ASSERT_TRUE(made) << made.error().message;
  worker::Worker good = std::move(*made);
  Runner good_run([&] { return good.run(stop_worker); });
  const bool done = coordinator_run.finished_within(kStudyTimeout);
  stop_coordinator = true;
  ASSERT_TRUE(done);
  EXPECT_TRUE(coordinator_run.get());
  ASSERT_TRUE(good_run.finished_within(std::chrono::seconds(20)));
  EXPECT_TRUE(good_run.get());
  auto reader = storage::StudyDb::open_read_only(db.string());
  ASSERT_TRUE(reader);
  auto snapshot = reader->load_snapshot();
  ASSERT_TRUE(snapshot);
  ASSERT_EQ(snapshot->results.size(), 3u);
  for (const auto& r : snapshot->results) EXPECT_EQ(r.worker, "w-good") << "case " << r.case_id;
}

}  // namespace
}  // namespace vivfarm::farm_test
