// Leases that come back without an outcome, and what they cost (docs/protocol.md, "Leases"):
// only the cases a lost worker had begun to run are charged to their designs (worker_lost);
// those waiting in its prefetch, and every case of a peer that takes cases and falls silent,
// go back uncharged; and a coordinator that was stopped for a while charges nothing to the
// workers that reconnected meanwhile, which keep their cases.
#include <gtest/gtest.h>
#include <signal.h>

#include <thread>

#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/raw_peer.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kStudyBound = std::chrono::seconds(240);
constexpr auto kReplyBound = std::chrono::milliseconds(10000);
// The coordinator drops a silent worker after kPeerTimeout (2 s) and scans every 100 ms.
constexpr auto kDropBound = std::chrono::seconds(10);

int count_state(const storage::StudySnapshot& study, storage::CaseState state) {
  int n = 0;
  for (const auto& c : study.cases) n += c.state == state ? 1 : 0;
  return n;
}

// Runs the rest of the study with one healthy worker and waits for the coordinator to end.
void finish_study(ChildProcess& coordinator, const std::string& endpoint, const fs::path& dir) {
  ChildProcess worker({"worker", "--connect", endpoint, "--jobs", "2", "--name", "healthy", "--until-done"},
                      dir / "healthy.log");
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << "the study did not complete\n" << coordinator.log_text();
  EXPECT_EQ(*code, 0) << coordinator.log_text();
}

TEST(LostLeases, TheCasesAKilledWorkerHadOnlyPrefetchedAreNotCharged) {
  // Three kills of a worker that prefetched every case (the loss limit is 3): before, every
  // case it held was charged each time, and all those not yet done ended failed.
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 12;
  options.t_end = 0.3;  // s: about half a CPU second a case
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();

  for (int kill = 1; kill <= 3; ++kill) {
    const std::string name = "greedy-" + std::to_string(kill);
    ChildProcess greedy({"worker", "--connect", endpoint, "--jobs", "1", "--prefetch", "100", "--name", name},
                        dir.path() / (name + ".log"));
    ASSERT_TRUE(wait_for(
        name + " to hold two cases or more",
        [&] {
          int held = 0;
          for (const auto& c : read_study(db).cases)
            held += c.state == storage::CaseState::leased && c.lease_worker == name ? 1 : 0;
          return held >= 2;  // one running, at least one waiting behind it
        },
        std::chrono::seconds(60), std::chrono::milliseconds(5)))
        << coordinator.log_text();
    greedy.kill9();  // running its first case, or about to
    ASSERT_TRUE(wait_for(
        "the coordinator to take back " + name + "'s cases",
        [&] { return count_state(read_study(db), storage::CaseState::leased) == 0; }, kDropBound))
        << coordinator.log_text();
  }
  EXPECT_EQ(count_state(read_study(db), storage::CaseState::failed), 0);
  int charged = 0;
  for (const auto& c : read_study(db).cases) charged += c.failure_kind == "worker_lost" ? 1 : 0;
  EXPECT_LE(charged, 3);  // at most the one case running at each kill
  EXPECT_NE(coordinator.log_text().find("before it began to run it"), std::string::npos);

  finish_study(coordinator, endpoint, dir.path());
  const storage::StudySnapshot study = read_study(db);
  EXPECT_EQ(study.results.size(), static_cast<std::size_t>(options.n_designs) + 1);
  EXPECT_EQ(count_state(study, storage::CaseState::failed), 0);
}

TEST(LostLeases, PeersThatTakeCasesAndFallSilentCostOnlyTheirLeases) {
  // Three Readies with a large credit followed by silence, four times over (the loss limit is
  // 3): before, this failed every case of the study.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 20);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  zmq::context_t context(1);
  for (int round = 1; round <= 4; ++round) {
    std::vector<std::unique_ptr<RawPeer>> takers;
    for (int k = 0; k < 3; ++k) {
      takers.push_back(std::make_unique<RawPeer>(context, endpoint));
      takers.back()->ready("taker-" + std::to_string(round) + "-" + std::to_string(k), 1000);
    }
    ASSERT_TRUE(wait_for(
        "every case leased to the takers of round " + std::to_string(round),
        [&] { return count_state(read_study(db), storage::CaseState::leased) == 21; }, kDropBound))
        << coordinator.log_text();
    ASSERT_TRUE(wait_for(
        "the coordinator to take back the cases of round " + std::to_string(round),
        [&] { return count_state(read_study(db), storage::CaseState::leased) == 0; }, kDropBound))
        << coordinator.log_text();
  }
  const storage::StudySnapshot taken = read_study(db);
  EXPECT_EQ(count_state(taken, storage::CaseState::failed), 0);
  for (const auto& c : taken.cases) EXPECT_GE(c.attempts, 4) << "case " << c.definition.id;
  finish_study(coordinator, endpoint, dir.path());
  EXPECT_EQ(read_study(db).results.size(), 21u);
}

TEST(LostLeases, AWorkerThatReconnectsWhileTheCoordinatorIsStoppedKeepsItsCase) {
  // A peer that speaks as a worker does: its case started, the coordinator stopped (SIGSTOP)
  // for twice the peer timeout, during which the peer gives up its connection and announces
  // itself again on a new one, as a worker does after kPeerTimeout without a word. Three
  // times: each time, before, the lease was charged as lost; the third failed the case.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  zmq::context_t context(1);
  constexpr std::uint64_t kInstance = 0x5eed5eed;
  auto peer = std::make_unique<RawPeer>(context, endpoint);
  peer->ready("steady", 1, 1, kInstance);
  const auto given = peer->next(wire::Envelope::kAssignment, kReplyBound);
  ASSERT_TRUE(given.has_value());
  const wire::CaseAssignment lease = given->assignment();
  peer->started(lease.study_key(), lease.case_id(), lease.attempt());
  const auto beat_for = [&](RawPeer& p, std::chrono::milliseconds how_long) {
    const auto until = std::chrono::steady_clock::now() + how_long;
    while (std::chrono::steady_clock::now() < until) {
      p.heartbeat();
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
  };
  beat_for(*peer, std::chrono::milliseconds(1000));
  for (int stop = 1; stop <= 3; ++stop) {
    coordinator.signal(SIGSTOP);
    beat_for(*peer, std::chrono::milliseconds(2200));  // then it gives up this connection
    peer = std::make_unique<RawPeer>(context, endpoint);
    peer->ready("steady", 0, 1, kInstance);
    peer->started(lease.study_key(), lease.case_id(), lease.attempt());
    beat_for(*peer, std::chrono::milliseconds(1800));
    coordinator.signal(SIGCONT);
    beat_for(*peer, std::chrono::milliseconds(3000));  // more than the peer timeout
  }
  wire::Envelope request = proto::make_envelope();
  request.mutable_status_request();
  peer->send(request);
  const auto status = peer->next(wire::Envelope::kStatusReply, kReplyBound);
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->status_reply().retries(), 0u) << coordinator.log_text();
  EXPECT_EQ(status->status_reply().running(), 1u);
  EXPECT_EQ(status->status_reply().failed(), 0u);
  wire::Envelope result = ok_outcome(lease.study_key(), lease.case_id(), lease.attempt());
  result.mutable_outcome()->set_credit(0);
  peer->send(result);
  ASSERT_TRUE(peer->next(wire::Envelope::kAck, kReplyBound).has_value());
  const storage::StudySnapshot study = read_study(db);
  ASSERT_EQ(study.results.size(), 1u);
  EXPECT_EQ(study.results[0].case_id, lease.case_id());
  EXPECT_EQ(study.cases[static_cast<std::size_t>(lease.case_id())].attempts, 1);
  EXPECT_NE(coordinator.log_text().find("kept from its previous connection"), std::string::npos);
}

TEST(LostLeases, ARealWorkerKeepsItsRunningCaseThroughACoordinatorStop) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 1;
  options.t_end = 5.0;  // s: about eight CPU seconds a case, running well past the stop below
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  ChildProcess worker(
      {"worker", "--connect", endpoint, "--jobs", "2", "--prefetch", "0", "--name", "steady", "--until-done"},
      dir.path() / "worker.log");
  ASSERT_TRUE(wait_for(
      "both cases leased to the worker",
      [&] { return count_state(read_study(db), storage::CaseState::leased) == 2; }, std::chrono::seconds(60),
      std::chrono::milliseconds(5)));
  coordinator.signal(SIGSTOP);
  // Stopped until the worker has given up its connection (kPeerTimeout, 2 s) and opened another.
  EXPECT_TRUE(wait_for(
      "the worker to reconnect", [&] { return worker.log_text().find("reconnecting") != std::string::npos; },
      std::chrono::seconds(30)));
  coordinator.signal(SIGCONT);
  // Before, its old connection was dropped two seconds later and both running cases charged
  // as lost (then run again, or recorded from the new connection if they ended first).
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text();
  const storage::StudySnapshot study = read_study(db);
  ASSERT_EQ(study.results.size(), 2u);
  for (const auto& c : study.cases) {
    EXPECT_EQ(c.attempts, 1) << "case " << c.definition.id << " was run again";
    EXPECT_EQ(c.failure_kind, "") << "case " << c.definition.id << " was taken back";
  }
  EXPECT_NE(worker.log_text().find("reconnecting"), std::string::npos) << worker.log_text();
}

}  // namespace
}  // namespace vivfarm::farm_test
