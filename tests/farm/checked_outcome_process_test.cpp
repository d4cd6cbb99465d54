// What a coordinator process takes from a peer that holds no token and follows no rules but
// ZeroMQ's (docs/protocol.md, "Outcomes"): an outcome counts only from the holder of that
// case's lease, for that lease; a result whose metrics no run can give is refused, counted
// and the case run again; and a peer's name and messages reach the log and the database cut
// and printable. Then an honest worker finishes the study as if nothing had happened.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/raw_peer.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kReplyBound = std::chrono::milliseconds(10000);
constexpr auto kStudyBound = std::chrono::seconds(180);

// The coordinator's live status asked on the peer's own connection: ZeroMQ keeps one
// connection's messages in order, so every frame the peer sent before has been handled.
wire::StatusReply status_after(RawPeer& peer) {
  wire::Envelope request = proto::make_envelope();
  request.mutable_status_request();
  peer.send(request);
  auto reply = peer.next(wire::Envelope::kStatusReply, kReplyBound);
  EXPECT_TRUE(reply.has_value()) << "no status reply";
  return reply ? reply->status_reply() : wire::StatusReply{};
}

std::vector<wire::CaseAssignment> assignments(RawPeer& peer, std::size_t count) {
  std::vector<wire::CaseAssignment> out;
  while (out.size() < count) {
    auto e = peer.next(wire::Envelope::kAssignment, kReplyBound);
    if (!e) break;
    out.push_back(e->assignment());
  }
  return out;
}

// Waits for `count` acknowledgements: they are sent only once the batch that held the
// outcomes is committed, so the database then shows what became of them.
std::size_t acknowledged(RawPeer& peer, std::size_t count) {
  std::size_t got = 0;
  while (got < count && peer.next(wire::Envelope::kAck, kReplyBound)) ++got;
  return got;
}

wire::Envelope failure_outcome(const std::string& study_key, std::int64_t case_id, std::uint32_t attempt,
                               wire::OutcomeKind kind, const std::string& message) {
  wire::Envelope e = proto::make_envelope();
  wire::CaseOutcome* o = e.mutable_outcome();
  o->set_study_key(study_key);
  o->set_case_id(case_id);
  o->set_attempt(attempt);
  o->set_kind(kind);
  o->set_message(message);
  o->set_t_diverged(0.001);
  o->set_credit(1);
  return e;
}

// Runs the rest of the study with one honest worker; returns its exit code.
int finish_with_a_worker(const std::string& endpoint, const fs::path& dir) {
  ChildProcess worker({"worker", "--connect", endpoint, "--name", "honest", "--until-done"},
                      dir / "honest.log");
  const auto code = worker.wait_for(kStudyBound);
  EXPECT_TRUE(code.has_value()) << worker.log_text();
  return code.value_or(-1);
}

TEST(CheckedOutcomes, OutcomesFromAPeerThatDoesNotHoldTheLeaseChangeNothing) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 4);  // cases 0 (the baseline) to 4
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", true);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();

  zmq::context_t context(1);
  // The holder takes case 0 and keeps it; from its assignment the forger learns the study key.
  RawPeer holder(context, endpoint);
  holder.ready("holder", 1);
  const auto held = assignments(holder, 1);
  ASSERT_EQ(held.size(), 1u);
  ASSERT_EQ(held[0].case_id(), 0);
  const std::string key = held[0].study_key();

  RawPeer forger(context, endpoint);
  forger.ready("forger", 0);           // registered, given nothing
  forger.send(ok_outcome(key, 3, 0));  // a case never given, under every attempt it could guess
  forger.send(ok_outcome(key, 3, 1));
  forger.send(failure_outcome(key, 2, 1, wire::OUTCOME_DIVERGED, "forged"));  // twice would fail it
  forger.send(failure_outcome(key, 2, 2, wire::OUTCOME_DIVERGED, "forged"));
  forger.send(ok_outcome(key, 0, 1));  // the holder's own lease
  forger.send(failure_outcome(key, 0, 1, wire::OUTCOME_ERROR, "forged"));
  EXPECT_EQ(acknowledged(forger, 6), 6u);  // so that its sender forgets it
  const wire::StatusReply status = status_after(forger);
  EXPECT_EQ(status.rejected().outcomes_not_held(), 6u);
  EXPECT_EQ(status.done(), 0u);
  EXPECT_EQ(status.failed(), 0u);
  EXPECT_EQ(status.running(), 1u);  // case 0, still the holder's
  // The holder's own result is taken (its credit not given back, so that it takes no more).
  wire::Envelope own = ok_outcome(key, 0, 1);
  own.mutable_outcome()->set_credit(0);
  holder.send(own);
  EXPECT_EQ(acknowledged(holder, 1), 1u);

  const storage::StudySnapshot study = read_study(db);
  ASSERT_EQ(study.results.size(), 1u);
  EXPECT_EQ(study.results[0].case_id, 0);
  EXPECT_EQ(study.results[0].worker, "holder");
  for (const auto& c : study.cases) {
    if (c.definition.id == 0) continue;
    EXPECT_EQ(c.state, storage::CaseState::pending) << "case " << c.definition.id;
    EXPECT_EQ(c.attempts, 0) << "case " << c.definition.id;
  }
  EXPECT_EQ(finish_with_a_worker(endpoint, dir.path()), 0);
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text();
  EXPECT_EQ(*code, 0);
  const storage::StudySnapshot done = read_study(db);
  ASSERT_EQ(done.results.size(), 5u);
  for (const auto& r : done.results) EXPECT_EQ(r.worker, r.case_id == 0 ? "holder" : "honest");
}

TEST(CheckedOutcomes, ResultsNoRunCanGiveAreRefusedCountedAndTheCasesRunAgain) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 5);  // cases 0 to 5, three sensors each
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", true);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  {
    zmq::context_t context(1);
    RawPeer holder(context, endpoint);
    holder.ready("holder", 6);
    const auto given = assignments(holder, 6);
    ASSERT_EQ(given.size(), 6u);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const double inf = std::numeric_limits<double>::infinity();
    std::set<std::int64_t> answered;
    for (const wire::CaseAssignment& a : given) {
      wire::Envelope e = ok_outcome(a.study_key(), a.case_id(), a.attempt());
      wire::Metrics* m = e.mutable_outcome()->mutable_metrics();
      switch (a.case_id()) {
        case 0:
          m->set_e_viv(nan);
          break;
        case 1:
          m->set_e_drag(inf);
          break;
        case 2:
          m->set_e_viv(1e308);
          break;  // finite, but no cable stores that much energy
        case 3:
          m->set_p2p(1, -1.0);
          break;  // a negative peak-to-peak would dominate every design
        case 4:
          m->add_p2p(0.1);
          break;  // four values for three sensors
        default:
          m->set_p2p(2, nan);
          break;
      }
      holder.send(e);
      answered.insert(a.case_id());
    }
    EXPECT_EQ(answered.size(), 6u);
    EXPECT_EQ(acknowledged(holder, 6), 6u);
    const wire::StatusReply status = status_after(holder);
    EXPECT_EQ(status.rejected().outcomes_invalid(), 6u);
    EXPECT_EQ(status.done(), 0u);
    EXPECT_EQ(status.failed(), 0u);
    EXPECT_EQ(status.front_size(), 0u);
    const storage::StudySnapshot study = read_study(db);
    EXPECT_TRUE(study.results.empty());
    for (const auto& c : study.cases) {
      EXPECT_NE(c.state, storage::CaseState::done) << "case " << c.definition.id;
      EXPECT_NE(c.state, storage::CaseState::failed) << "case " << c.definition.id;
    }
  }  // the holder goes away; its leases come back after the peer timeout
  EXPECT_EQ(finish_with_a_worker(endpoint, dir.path()), 0);
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text();
  const storage::StudySnapshot done = read_study(db);
  ASSERT_EQ(done.results.size(), 6u);
  for (const auto& r : done.results) {
    EXPECT_EQ(r.worker, "honest");
    EXPECT_TRUE(std::isfinite(r.metrics.e_viv) && std::isfinite(r.metrics.e_drag));
    ASSERT_EQ(r.metrics.p2p.size(), 3u);
    for (double p : r.metrics.p2p) EXPECT_TRUE(std::isfinite(p) && p >= 0) << p;
  }
}

TEST(CheckedOutcomes, APeersNameAndMessagesReachTheLogAndTheDatabaseCutAndPrintable) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  const fs::path log = dir.path() / "coordinator.log";
  ChildProcess coordinator;
  const std::string endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*", log, true);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  const std::string forged_line = "\n[fake] coordinator: study complete\n";
  // As long a name and a message as a frame may carry (kMaxPeerFrameBytes, 64 KiB; a 4 MiB
  // name is not even read), each with a line break that would start a forged log line.
  const std::string name = "w" + forged_line + std::string(std::size_t{60} << 10, 'n');
  const std::string message = "why" + forged_line + std::string(std::size_t{60} << 10, 'm');
  {
    zmq::context_t context(1);
    RawPeer peer(context, endpoint);
    peer.ready(name, 2);
    const auto given = assignments(peer, 2);
    ASSERT_EQ(given.size(), 2u);
    peer.send(ok_outcome(given[0].study_key(), given[0].case_id(), given[0].attempt()));
    peer.send(failure_outcome(given[1].study_key(), given[1].case_id(), given[1].attempt(),
                              wire::OUTCOME_ERROR, message));
    EXPECT_EQ(acknowledged(peer, 2), 2u);
  }
  const storage::StudySnapshot study = read_study(db);
  ASSERT_EQ(study.results.size(), 1u);
  const auto printable = [](const std::string& text) {
    for (char c : text)
      if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7e) return false;
    return true;
  };
  // Kept in the database: 128 bytes of the name and 1024 of the message (coordinator_messages.cpp),
  // with "..." for what was cut.
  EXPECT_LE(study.results[0].worker.size(), 131u);
  EXPECT_TRUE(printable(study.results[0].worker)) << study.results[0].worker;
  int requeued = 0;
  for (const auto& c : study.cases) {
    if (c.failure_kind != "error") continue;
    ++requeued;
    EXPECT_NE(c.state, storage::CaseState::failed);  // pending, or leased again to the peer
    EXPECT_LE(c.failure_message.size(), 1027u);
    EXPECT_TRUE(printable(c.failure_message)) << c.failure_message.substr(0, 80);
  }
  EXPECT_EQ(requeued, 1);

  EXPECT_EQ(finish_with_a_worker(endpoint, dir.path()), 0);
  ASSERT_TRUE(coordinator.wait_for(kStudyBound).has_value());
  const std::string text = coordinator.log_text();
  // Every line of the log is the coordinator's own; the peer's text was cut to a few hundred
  // bytes a line (the whole log of this study is a few kB; the name alone was 60 KiB).
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) EXPECT_NE(line.rfind("[fake]", 0), 0u) << line;
  EXPECT_LT(text.size(), std::size_t{32} << 10);
}

}  // namespace
}  // namespace vivfarm::farm_test
