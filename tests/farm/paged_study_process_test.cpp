// A plain study larger than the coordinator's window of pending cases, served by a `vivfarm
// coordinator` process to a peer of this test that answers every case at once, through a
// kill -9 of the coordinator and its restart: every case is recorded once, with the first
// result sent for it; outcomes re-sent for cases long final (paged out) are acknowledged and
// change nothing; and the front the coordinator keeps, as the one it rebuilds a page at a
// time when it opens the finished study, is the exact front of the results.
#include <gtest/gtest.h>

#include <csignal>
#include <map>
#include <optional>
#include <random>
#include <set>
#include <string>

#include <zmq.hpp>

#include "coordinator/status_client.hpp"
#include "proto/frame_codec.hpp"
#include "results/study_front.hpp"
#include "tests/farm/farm_checks.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/raw_peer.hpp"

namespace vivfarm::farm_test {
namespace {

// Twice the coordinator's window of 4096 pending cases and more (kPendingWindow,
// coordinator.cpp): the first session pages its second window in while the first is still in
// flight, and is killed past it; the second pages the rest in from where the first stopped.
constexpr int kDesigns = 9000;
constexpr std::size_t kKilledAfter = 5000;  // acknowledgements
constexpr std::uint32_t kCredit = 64;
constexpr auto kServeBound = std::chrono::seconds(120);
constexpr auto kStatusBound = std::chrono::milliseconds(5000);

// The objectives this peer reports for a case, drawn from its id (a re-sent outcome carries
// the same), over a trade-off of E_VIV against the P2P so that the front has several members.
struct Answer {
  double e_viv = 0, p2p = 0;  // J, m
};
Answer answer_of(std::int64_t case_id) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(case_id) * 0x9E3779B97F4A7C15ull + 1);
  std::uniform_real_distribution<double> u(0.5, 1.5);
  return {u(rng), 0.1 * u(rng)};
}

// A worker written by hand: takes every assignment and answers it at once, keeps each
// outcome until it is acknowledged (as a real worker's outbox does), and heartbeats.
class AnsweringPeer {
 public:
  static constexpr const char* kName = "pager:1";

  AnsweringPeer(zmq::context_t& context, const std::string& endpoint)
      : socket_(context, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    socket_.connect(endpoint);
    ready();
  }

  // Serves until `done()` holds; false when `bound` passed first.
  template <class Done>
  bool serve(Done done, std::chrono::seconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    auto last_beat = std::chrono::steady_clock::now();
    while (!done()) {
      const auto now = std::chrono::steady_clock::now();
      if (now > deadline) return false;
      if (now - last_beat > std::chrono::milliseconds(300)) {
        wire::Envelope beat = proto::make_envelope();
        beat.mutable_heartbeat();
        send(beat);
        last_beat = now;
      }
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, std::chrono::milliseconds(50));
      zmq::message_t frame;
      while (!done() && socket_.recv(frame, zmq::recv_flags::dontwait)) {
        wire::Envelope e;
        if (e.ParseFromArray(frame.data(), static_cast<int>(frame.size()))) take(e);
      }
    }
    return true;
  }

  void send(wire::Envelope e) {
    const std::string payload = proto::encode_frame(e);
    socket_.send(zmq::buffer(payload), zmq::send_flags::dontwait);
  }
  // Every outcome not acknowledged yet, again (to a restarted coordinator), from `other`'s outbox.
  void resend_outbox_of(const AnsweringPeer& other) {
    outbox_ = other.outbox_;
    for (const auto& [id, outcome] : outbox_) send(outcome);
  }

  const std::string& study_key() const { return study_key_; }
  std::size_t acks() const { return acks_; }
  bool complete() const { return complete_; }
  std::size_t unacknowledged() const { return outbox_.size(); }
  const std::map<std::int64_t, int>& assignments() const { return assignments_; }

 private:
  void ready() {
    wire::Envelope e = proto::make_envelope();
    e.mutable_ready()->set_worker_name(kName);
    e.mutable_ready()->set_jobs(1);
    e.mutable_ready()->set_credit(kCredit);
    send(e);
  }
  void take(const wire::Envelope& e) {
    if (e.has_assignment()) {
      const wire::CaseAssignment& a = e.assignment();
      study_key_ = a.study_key();
      ++assignments_[a.case_id()];
      const Answer answer = answer_of(a.case_id());
      wire::Envelope outcome = ok_outcome(a.study_key(), a.case_id(), a.attempt(), answer.e_viv, answer.p2p);
      outcome.mutable_outcome()->set_worker_name(kName);
      outbox_[a.case_id()] = outcome;
      send(outcome);
    } else if (e.has_ack()) {
      outbox_.erase(e.ack().case_id());
      ++acks_;
    } else if (e.has_rejoin()) {
      ready();
    } else if (e.has_study_complete()) {
      complete_ = true;
    }
  }

  zmq::socket_t socket_;
  std::string study_key_;
  std::map<std::int64_t, wire::Envelope> outbox_;  // outcomes sent, not yet acknowledged
  std::map<std::int64_t, int> assignments_;        // leases received, by case
  std::size_t acks_ = 0;
  bool complete_ = false;
};

wire::StatusReply live_status(const std::string& endpoint) {
  auto status = coordinator::request_live_status(endpoint, kStatusBound);
  EXPECT_TRUE(status) << status.error().message;
  return status ? *status : wire::StatusReply{};
}

TEST(PagedStudyProcess, AStudyLargerThanTheWindowIsRecordedOnceThroughAKillWithTheExactFront) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = kDesigns;
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);
  const std::size_t cases = static_cast<std::size_t>(kDesigns) + 1;
  const fs::path log = dir.path() / "coordinator.log";
  zmq::context_t context(1);

  // First session: past the first window, then kill -9 with a round of outcomes in flight.
  ChildProcess coordinator;
  std::string endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", log, false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  auto first = std::make_unique<AnsweringPeer>(context, endpoint);
  ASSERT_TRUE(first->serve([&] { return first->acks() >= kKilledAfter; }, kServeBound))
      << coordinator.log_text();
  // Stopped, it leaves the outcomes of the assignments it had sent unread: the kill finds
  // their leases stored, for the next coordinator to void (and to take from this worker).
  coordinator.signal(SIGSTOP);
  const auto drained = std::chrono::steady_clock::now() + std::chrono::milliseconds(300);
  first->serve([&] { return std::chrono::steady_clock::now() > drained; }, kServeBound);
  ASSERT_GT(first->unacknowledged(), 0u);
  coordinator.kill9();
  std::map<std::int64_t, int> leases = first->assignments();

  // Second session: the peer re-sends what was not acknowledged (voided leases, held by its
  // name, or results committed before the kill: duplicates), then outcomes for long-final
  // cases with other values, and one for a case never leased (not held: refused).
  endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", log, false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  AnsweringPeer second(context, endpoint);
  second.resend_outbox_of(*first);
  const std::string key = first->study_key();
  first.reset();
  constexpr int kStale = 20;
  for (std::int64_t id = 1; id <= kStale; ++id) second.send(ok_outcome(key, id, 1, 1e3, 9.0));
  second.send(ok_outcome(key, static_cast<std::int64_t>(cases) - 1, 1, 1e3, 9.0));
  ASSERT_TRUE(second.serve([&] { return second.complete(); }, kServeBound)) << coordinator.log_text();
  for (const auto& [id, n] : second.assignments()) leases[id] += n;

  const wire::StatusReply served = live_status(endpoint);
  EXPECT_EQ(served.done(), cases);
  EXPECT_EQ(served.pending() + served.running() + served.failed(), 0u);
  EXPECT_EQ(served.rejected().outcomes_not_held(), 1u);
  EXPECT_GE(served.duplicates(), static_cast<std::uint64_t>(kStale));

  // Every case recorded once, with the first result sent for it.
  const storage::StudySnapshot study = read_study(db);
  ASSERT_EQ(study.results.size(), cases);
  for (const storage::CaseResult& r : study.results) {
    const Answer answer = answer_of(r.case_id);
    EXPECT_EQ(r.metrics.e_viv, answer.e_viv) << "case " << r.case_id;
    EXPECT_EQ(r.metrics.p2p.at(0), answer.p2p) << "case " << r.case_id;
  }
  for (const storage::CaseRecord& c : study.cases) EXPECT_EQ(c.state, storage::CaseState::done);
  // Leased once each, but for those in flight at the kill (at most a round of credit).
  ASSERT_EQ(leases.size(), cases);
  std::size_t twice = 0;
  for (const auto& [id, n] : leases) {
    EXPECT_LE(n, 2) << "case " << id;
    twice += n == 2 ? 1 : 0;
  }
  EXPECT_LE(twice, static_cast<std::size_t>(kCredit));

  // The front the coordinator kept over the restart (rebuilt when it opened, then added to)
  // is the brute-force front of the results, with the selection of a rebuild of them all.
  const std::set<std::int64_t> exact = brute_force_front(study.cases, study.results);
  const results::StudyFront rebuilt =
      results::rebuild_front(study.cases, study.results, study.definition.objective_names.size());
  ASSERT_GE(exact.size(), 2u);
  const auto ids = rebuilt.archive.case_ids();
  EXPECT_EQ(std::set<std::int64_t>(ids.begin(), ids.end()), exact);
  ASSERT_TRUE(rebuilt.selected);
  EXPECT_EQ(served.front_size(), exact.size());
  EXPECT_EQ(served.selected_case(), *rebuilt.selected);

  // Opened again on the finished study, it rebuilds the same front a page at a time.
  coordinator.signal(SIGTERM);
  ASSERT_TRUE(coordinator.wait_for(std::chrono::seconds(30))) << coordinator.log_text();
  endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", log, false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  const wire::StatusReply reopened = live_status(endpoint);
  EXPECT_EQ(reopened.done(), cases);
  EXPECT_EQ(reopened.front_size(), exact.size());
  EXPECT_EQ(reopened.selected_case(), *rebuilt.selected);
  coordinator.signal(SIGTERM);
  EXPECT_TRUE(coordinator.wait_for(std::chrono::seconds(30)));
}

}  // namespace
}  // namespace vivfarm::farm_test
