// Garbage, truncated, oversized, wrong-version and unexpected frames sent to
// a coordinator process's port: each is refused (the sender is told why) and
// counted in the live status, and the coordinator goes on serving a study.
// Also: a worker facing a coordinator of another protocol version says so
// in its log and exits.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>
#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/loopback_tcp.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kReplyBound = std::chrono::seconds(10);

// The next envelope the socket receives within the bound (nullopt if none).
std::optional<wire::Envelope> receive(zmq::socket_t& socket) {
  zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
  zmq::poll(&item, 1, std::chrono::duration_cast<std::chrono::milliseconds>(kReplyBound));
  zmq::message_t frame;
  if (!socket.recv(frame, zmq::recv_flags::dontwait)) return std::nullopt;
  wire::Envelope envelope;
  if (!envelope.ParseFromArray(frame.data(), static_cast<int>(frame.size()))) return std::nullopt;
  return envelope;
}

wire::RefusalReason refusal_after(zmq::socket_t& socket, const std::vector<std::string>& parts) {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    socket.send(zmq::buffer(parts[i]),
                i + 1 < parts.size() ? zmq::send_flags::sndmore : zmq::send_flags::none);
  }
  auto reply = receive(socket);
  if (!reply || !reply->has_refusal()) return wire::REFUSAL_UNSPECIFIED;
  EXPECT_EQ(reply->refusal().supported_version(), proto::kProtocolVersion);
  return reply->refusal().reason();
}

TEST(BadFramesProcess, RefusedCountedAndTheCoordinatorKeepsServing) {
  TempDir dir;
  TestStudyOptions options;
  options.n_designs = 4;
  const fs::path db = dir.path() / "study.db";
  create_study_db(write_test_spec(dir.path(), options), db);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();

  zmq::context_t context(1);
  zmq::socket_t peer(context, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(endpoint);

  wire::Envelope ready = proto::make_envelope();
  ready.mutable_ready()->set_worker_name("hostile");
  ready.mutable_ready()->set_jobs(1);
  const std::string valid_ready = proto::encode_frame(ready);
  const std::string truncated = valid_ready.substr(0, valid_ready.size() - 3);
  const std::string oversized(proto::kMaxPeerFrameBytes + 1, 'x');
  wire::Envelope future = proto::make_envelope();
  future.mutable_heartbeat();
  future.set_protocol_version(proto::kProtocolVersion + 1);
  const std::string wrong_version = future.SerializeAsString();
  wire::Envelope assignment = proto::make_envelope();
  assignment.mutable_assignment()->set_case_id(1);
  const std::string unexpected = proto::encode_frame(assignment);
  // Bytes that are no frame, a NUL among them (the bare literal would end at it).
  const std::string garbage("\xff\x00garbage\x13\x37", 11);

  EXPECT_EQ(refusal_after(peer, {garbage}), wire::REFUSAL_MALFORMED);
  EXPECT_EQ(refusal_after(peer, {truncated}), wire::REFUSAL_MALFORMED);
  EXPECT_EQ(refusal_after(peer, {valid_ready, valid_ready}), wire::REFUSAL_MALFORMED);
  EXPECT_EQ(refusal_after(peer, {oversized}), wire::REFUSAL_OVERSIZED);
  EXPECT_EQ(refusal_after(peer, {wrong_version}), wire::REFUSAL_WRONG_VERSION);
  EXPECT_EQ(refusal_after(peer, {unexpected}), wire::REFUSAL_UNEXPECTED);

  // Bytes that are not even ZeroMQ: libzmq drops the connection in its
  // handshake; the coordinator never sees a frame and must not notice.
  const int raw = connect_loopback(tcp_port(endpoint));
  ASSERT_GE(raw, 0);
  const std::string junk(4096, '\x7f');
  EXPECT_GT(write(raw, junk.data(), junk.size()), 0);
  close(raw);

  // The counts, from `vivfarm status --connect --json`: 3 malformed (garbage,
  // truncated, two frames), 1 oversized, 1 wrong version, 1 unexpected.
  const fs::path status_out = dir.path() / "status.json";
  ASSERT_EQ(run_vivfarm({"status", "--connect", endpoint, "--json"}, status_out, std::chrono::seconds(30)),
            0);
  std::ifstream in(status_out);
  const nlohmann::json status = nlohmann::json::parse(in, nullptr, false);
  ASSERT_FALSE(status.is_discarded());
  EXPECT_EQ(status["rejected_frames"]["malformed"], 3);
  EXPECT_EQ(status["rejected_frames"]["oversized"], 1);
  EXPECT_EQ(status["rejected_frames"]["wrong_version"], 1);
  EXPECT_EQ(status["rejected_frames"]["unexpected"], 1);
  EXPECT_EQ(status["cases"]["done"], 0);

  // Still serving: a worker runs the whole study.
  ChildProcess w({"worker", "--connect", endpoint, "--jobs", "2", "--until-done"}, dir.path() / "worker.log");
  auto code = w.wait_for(std::chrono::seconds(180));
  ASSERT_TRUE(code.has_value()) << w.log_text() << coordinator.log_text();
  EXPECT_EQ(*code, 0);
  const storage::StudySnapshot study = read_study(db);
  EXPECT_EQ(study.results.size(), static_cast<std::size_t>(options.n_designs) + 1);
  coordinator.signal(SIGTERM);
  auto stopped = coordinator.wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(stopped.has_value());
  EXPECT_EQ(*stopped, 0) << coordinator.log_text();
}

TEST(BadFramesProcess, WorkerFacingAnotherProtocolVersionLogsItAndExits) {
  TempDir dir;
  zmq::context_t context(1);
  zmq::socket_t router(context, zmq::socket_type::router);
  router.set(zmq::sockopt::linger, 0);
  router.bind("tcp://127.0.0.1:*");
  const std::string endpoint = router.get(zmq::sockopt::last_endpoint);

  // First as a coordinator of a newer version would answer: in its own version.
  ChildProcess w({"worker", "--connect", endpoint}, dir.path() / "worker.log");
  zmq::pollitem_t item{router.handle(), 0, ZMQ_POLLIN, 0};
  zmq::poll(&item, 1, std::chrono::milliseconds(10000));
  std::vector<zmq::message_t> frames;
  ASSERT_TRUE(zmq::recv_multipart(router, std::back_inserter(frames), zmq::recv_flags::dontwait));
  ASSERT_EQ(frames.size(), 2u);
  wire::Envelope hello;
  ASSERT_TRUE(hello.ParseFromArray(frames[1].data(), static_cast<int>(frames[1].size())));
  EXPECT_TRUE(hello.has_ready());
  EXPECT_EQ(hello.protocol_version(), proto::kProtocolVersion);
  wire::Envelope newer;
  newer.set_protocol_version(proto::kProtocolVersion + 1);
  newer.mutable_heartbeat();
  const std::string payload = newer.SerializeAsString();
  router.send(zmq::buffer(frames[0].to_string()), zmq::send_flags::sndmore);
  router.send(zmq::buffer(payload), zmq::send_flags::none);
  auto code = w.wait_for(std::chrono::seconds(15));
  ASSERT_TRUE(code.has_value()) << "the worker kept going\n" << w.log_text();
  EXPECT_EQ(*code, 1);  // docs/protocol.md: 1 = refused (protocol version)
  EXPECT_NE(w.log_text().find("speaks another protocol"), std::string::npos) << w.log_text();
}

TEST(BadFramesProcess, AFloodOfGarbageIsCountedExactlyAndLoggedSparingly) {
  // Before, 100,000 ten-byte garbage frames wrote 14.5 MB of log in 4.2 s, beside the
  // database; each kind of refusal is now logged a few times a second at most.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  zmq::context_t context(1);
  zmq::socket_t peer(context, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(endpoint);
  constexpr int kFrames = 100000;
  const std::string garbage = "\xff\x01garbage!";  // ten bytes, not an Envelope
  for (int k = 0; k < kFrames; ++k) peer.send(zmq::buffer(garbage), zmq::send_flags::none);
  const fs::path status_out = dir.path() / "status.json";
  std::int64_t malformed = -1;
  EXPECT_TRUE(wait_for(
      "the coordinator to count every garbage frame",
      [&] {
        fs::remove(status_out);  // run_vivfarm appends
        if (run_vivfarm({"status", "--connect", endpoint, "--json"}, status_out, std::chrono::seconds(30)) !=
            0)
          return false;
        const nlohmann::json status = nlohmann::json::parse(file_text(status_out), nullptr, false);
        if (!status.is_object()) return false;
        malformed = status["rejected_frames"]["malformed"].get<std::int64_t>();
        return malformed >= kFrames;
      },
      std::chrono::seconds(120), std::chrono::milliseconds(200)));
  EXPECT_EQ(malformed, kFrames);
  // A line a second while the flood lasts (a few seconds), and one saying how many were left
  // out once it is over, beside the study's own lines: a few kilobytes. The bound is about a
  // seventieth of the 14.5 MB that one line per frame wrote.
  const std::string left_out = "'malformed' lines like the last one in the last second not logged";
  EXPECT_TRUE(wait_for(
      "the coordinator to say how many lines it left out",
      [&] { return coordinator.log_text().find(left_out) != std::string::npos; }, std::chrono::seconds(10)));
  const std::string log = coordinator.log_text();
  EXPECT_LT(log.size(), std::size_t{200} << 10) << log.substr(0, 2000);
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
}

TEST(BadFramesProcess, APeerThatTakesHundredsOfCasesAndFallsSilentWritesAFewLines) {
  // Before, each of the cases a silent peer had taken was logged as it went back to pending:
  // a line a case, as many as the peer asked for. Now at most 50 a second, and a count.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 300);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  zmq::context_t context(1);
  zmq::socket_t peer(context, zmq::socket_type::dealer);
  peer.set(zmq::sockopt::linger, 0);
  peer.connect(endpoint);
  wire::Envelope ready = proto::make_envelope();
  ready.mutable_ready()->set_worker_name("greedy");
  ready.mutable_ready()->set_jobs(1);
  ready.mutable_ready()->set_credit(1024);  // the coordinator's most
  peer.send(zmq::buffer(proto::encode_frame(ready)), zmq::send_flags::none);
  // Then silence: after the peer timeout (2 s) every case it took goes back to pending.
  const auto back = [&] {
    const std::string log = coordinator.log_text();
    std::size_t lines = 0;
    for (std::size_t at = log.find("back to pending"); at != std::string::npos;
         at = log.find("back to pending", at + 1))
      ++lines;
    return lines;
  };
  const std::string count = "'requeue' lines like the last one in the last second not logged";
  EXPECT_TRUE(wait_for(
      "the silent peer's cases to be put back and counted",
      [&] { return coordinator.log_text().find(count) != std::string::npos; }, std::chrono::seconds(30)))
      << coordinator.log_text().substr(0, 4000);
  EXPECT_GT(back(), 0u);
  EXPECT_LE(back(), 50u);
  const storage::StudySnapshot study = read_study(db);
  EXPECT_EQ(storage::count_states(study.cases).leased, 0);
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
}

// The coordinator's peak resident memory (VmHWM of /proc/PID/status), in MiB; -1 unread.
double peak_rss_mib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;  // kB
  }
  return -1;
}

TEST(BadFramesProcess, FramesFarBeyondWhatAPeerSendsAreNeverHeldInMemory) {
  // Before, the cap was 64 MiB a frame, on every connection: 8 frames of 60 MiB at once took
  // the coordinator to 315 MiB. Now libzmq drops a connection whose frame announces more than
  // kPeerTransportMaxBytes (128 KiB) as soon as it reads the size, and frames between 64 KiB
  // and that are refused and counted.
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  const double before = peak_rss_mib(coordinator.pid());
  ASSERT_GT(before, 0);
  zmq::context_t context(1);
  std::vector<zmq::socket_t> peers;
  const std::string huge(std::size_t{60} << 20, 'x');
  constexpr int kHuge = 4;
  for (int k = 0; k < kHuge; ++k) {
    peers.emplace_back(context, zmq::socket_type::dealer);
    peers.back().set(zmq::sockopt::linger, 0);
    peers.back().connect(endpoint);
    peers.back().send(zmq::buffer(huge), zmq::send_flags::dontwait);
  }
  // And frames just over what a peer may send: refused, counted, answered.
  zmq::socket_t near(context, zmq::socket_type::dealer);
  near.set(zmq::sockopt::linger, 0);
  near.connect(endpoint);
  EXPECT_EQ(refusal_after(near, {std::string(proto::kMaxPeerFrameBytes + 1, 'y')}), wire::REFUSAL_OVERSIZED);
  // The coordinator answers a status client throughout, and then says what it refused.
  const fs::path status_out = dir.path() / "status.json";
  ASSERT_EQ(run_vivfarm({"status", "--connect", endpoint, "--json"}, status_out, std::chrono::seconds(30)),
            0);
  const nlohmann::json status = nlohmann::json::parse(file_text(status_out), nullptr, false);
  ASSERT_TRUE(status.is_object());
  EXPECT_EQ(status["rejected_frames"]["oversized"], 1);
  // Each huge frame read would have cost its 60 MiB (before, the peak rose by that much
  // at least); now none is read: the peak stays within a quarter of one.
  const double after = peak_rss_mib(coordinator.pid());
  EXPECT_LT(after - before, 15.0) << "peak resident memory went from " << before << " to " << after << " MiB";
  std::printf("coordinator peak resident memory: %.1f MiB before the frames, %.1f after\n", before, after);
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
}

}  // namespace
}  // namespace vivfarm::farm_test
