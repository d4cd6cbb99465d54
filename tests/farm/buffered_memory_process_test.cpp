// What a coordinator process holds for its peers is bounded in all, not per connection.
// libzmq stops reading a connection once ZMQ_RCVHWM messages wait, but it counts whole
// messages: the frames of a multipart message that never ends are all kept, unread by the
// coordinator, without limit (before: one connection sending 60 KiB frames with the "more"
// flag took a coordinator from 25 to 200 MiB in 3,000 frames). Now the coordinator measures
// what libzmq holds for each connection (bytes TCP delivered less the frames its loop took)
// and closes a connection holding more than a peer keeping the protocol can, and, while
// all hold more than --max-buffered-mib, the one holding most; and it serves at most
// --max-connections (docs/protocol.md, "Frames"). The peers here speak ZMTP 3 by hand on
// raw TCP sockets, since libzmq itself sends a multipart message only once it is complete.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <fstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <zmq.hpp>

#include "proto/curve_keys.hpp"
#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/loopback_tcp.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kStudyBound = std::chrono::seconds(180);
constexpr std::size_t kFrameBytes = std::size_t{60} << 10;  // under kMaxPeerFrameBytes: each frame is valid

// A peer speaking ZMTP 3.0 (RFC 23) with the NULL mechanism as a DEALER, by hand.
class RawZmtpPeer {
 public:
  explicit RawZmtpPeer(int port) {
    fd_ = connect_loopback(port);
    if (fd_ < 0) return;
    // The greeting: signature, version 3.0, mechanism NULL, as-server 0, filler.
    std::string greeting(64, '\0');
    greeting[0] = '\xff';
    greeting[9] = '\x7f';
    greeting[10] = 3;
    std::memcpy(&greeting[12], "NULL", 4);
    char theirs[64];
    if (!write_all(greeting) || !read_all(theirs, sizeof theirs)) return;
    // READY with Socket-Type DEALER, as a command frame.
    std::string ready = "\x05READY";
    ready += '\x0b';
    ready += "Socket-Type";
    ready += std::string("\x00\x00\x00\x06", 4);
    ready += "DEALER";
    handshaken_ = write_all(std::string{'\x04', static_cast<char>(ready.size())} + ready);
  }
  ~RawZmtpPeer() {
    if (fd_ >= 0) close(fd_);
  }
  RawZmtpPeer(const RawZmtpPeer&) = delete;
  RawZmtpPeer& operator=(const RawZmtpPeer&) = delete;

  bool handshaken() const { return handshaken_; }
  // One frame of `bytes` with the "more" flag: the message it belongs to never ends.
  bool send_more_frame(std::size_t bytes) {
    std::string frame(9, '\0');
    frame[0] = 0x03;  // MORE | LONG
    for (int i = 0; i < 8; ++i) frame[1 + i] = static_cast<char>((bytes >> (8 * (7 - i))) & 0xff);
    frame.append(bytes, 'x');
    return write_all(frame);
  }

 private:
  bool write_all(const std::string& bytes) {
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::send(fd_, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }
  bool read_all(char* out, std::size_t size) {
    std::size_t done = 0;
    while (done < size) {
      const ssize_t n = ::recv(fd_, out + done, size - done, 0);
      if (n <= 0) return false;
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  int fd_ = -1;
  bool handshaken_ = false;
};

// The process's resident memory, now (VmRSS) or at its peak (VmHWM), in MiB; -1 unread.
double memory_mib(pid_t pid, const std::string& field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::stod(line.substr(field.size() + 1)) / 1024.0;  // kB
  }
  return -1;
}

nlohmann::json live_status(const std::string& endpoint, const fs::path& dir,
                           const std::vector<std::string>& keys = {}) {
  static int calls = 0;
  const fs::path out = dir / ("status-" + std::to_string(++calls) + ".json");
  std::vector<std::string> args{"status", "--connect", endpoint, "--json", "--timeout", "10"};
  args.insert(args.end(), keys.begin(), keys.end());
  const int code = run_vivfarm(args, out, std::chrono::seconds(30));
  EXPECT_EQ(code, 0) << file_text(out);
  nlohmann::json status = nlohmann::json::parse(file_text(out), nullptr, false);
  EXPECT_TRUE(status.is_object()) << file_text(out);
  return status;
}

// The coordinator still serves: a real worker runs the whole study to its end.
void a_worker_finishes_the_study(ChildProcess& coordinator, const std::string& endpoint, const fs::path& db,
                                 const fs::path& dir, std::size_t cases) {
  ChildProcess worker({"worker", "--connect", endpoint, "--until-done"}, dir / "worker.log");
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text() << worker.log_text();
  EXPECT_EQ(*code, 0) << coordinator.log_text();
  EXPECT_EQ(read_study(db).results.size(), cases);
}

TEST(BufferedMemory, MessagesThatNeverEndAreCutOffNotHeld) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);  // 3 cases: the baseline and 2 designs
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  const double before = memory_mib(coordinator.pid(), "VmHWM");
  ASSERT_GT(before, 0);

  // Eight peers, each trying to make the coordinator hold a 64 MiB message that never ends:
  // 512 MiB if libzmq kept it all.
  constexpr int kPeers = 8;
  constexpr std::size_t kTried = std::size_t{64} << 20;
  std::atomic<int> cut_off{0};
  std::vector<std::thread> peers;
  for (int p = 0; p < kPeers; ++p) {
    peers.emplace_back([&] {
      RawZmtpPeer peer(tcp_port(endpoint));
      if (!peer.handshaken()) return;
      for (std::size_t sent = 0; sent < kTried; sent += kFrameBytes) {
        if (!peer.send_more_frame(kFrameBytes)) {
          ++cut_off;
          return;
        }
      }
    });
  }
  for (std::thread& t : peers) t.join();
  EXPECT_EQ(cut_off.load(), kPeers) << "each peer's connection is closed before its 64 MiB are taken";

  const nlohmann::json status = live_status(endpoint, dir.path());
  EXPECT_GE(status["rejected_frames"]["hoarding_connections"].get<int>(), kPeers);
  EXPECT_LE(status["buffered_bytes"].get<std::uint64_t>(), proto::kDefaultBufferedBudgetBytes);
  // One connection may hold 33 messages of 128 KiB (4.3 MiB) before it is closed, and the
  // coordinator measures every 20 ms: a peak far below the 512 MiB tried, and below what
  // one peer alone tried.
  const double after = memory_mib(coordinator.pid(), "VmHWM");
  EXPECT_LT(after - before, 64.0) << "peak resident memory went from " << before << " to " << after << " MiB";
  std::printf("coordinator peak resident memory: %.1f MiB before, %.1f after %d peers tried 64 MiB each\n",
              before, after, kPeers);
  EXPECT_NE(coordinator.log_text().find("held unread"), std::string::npos) << coordinator.log_text();
  a_worker_finishes_the_study(coordinator, endpoint, db, dir.path(), 3);
}

TEST(BufferedMemory, WhatAllConnectionsHoldTogetherStaysWithinTheBudget) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  ChildProcess coordinator;
  constexpr int kBudgetMib = 8;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", true,
                        {"--max-buffered-mib", std::to_string(kBudgetMib)});
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  // Twelve peers, each holding an unfinished message of 3 MiB: under what one connection may
  // hold (4.3 MiB), 36 MiB together, and then silent with the connection open.
  constexpr int kPeers = 12;
  constexpr std::size_t kHeld = std::size_t{3} << 20;
  std::vector<std::unique_ptr<RawZmtpPeer>> peers;
  int sent_all = 0;
  for (int p = 0; p < kPeers; ++p) {
    peers.push_back(std::make_unique<RawZmtpPeer>(tcp_port(endpoint)));
    ASSERT_TRUE(peers.back()->handshaken());
    bool ok = true;
    for (std::size_t sent = 0; ok && sent < kHeld; sent += kFrameBytes)
      ok = peers.back()->send_more_frame(kFrameBytes);
    if (ok) ++sent_all;
  }
  // Measured every 20 ms; a second is far more than enough.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const nlohmann::json status = live_status(endpoint, dir.path());
  // At most two messages of 3 MiB fit in 8 MiB: at least ten connections closed.
  EXPECT_GE(status["rejected_frames"]["hoarding_connections"].get<int>(), kPeers - kBudgetMib / 3)
      << status.dump();
  EXPECT_LE(status["buffered_bytes"].get<std::uint64_t>(), std::uint64_t{kBudgetMib} << 20) << status.dump();
  std::printf("%d peers sent 3 MiB each; the coordinator holds %llu KiB for its %d connections\n", sent_all,
              static_cast<unsigned long long>(status["buffered_bytes"].get<std::uint64_t>() >> 10),
              status["connections"].get<int>());
  a_worker_finishes_the_study(coordinator, endpoint, db, dir.path(), 3);
}

TEST(BufferedMemory, ConnectionsBeyondTheLimitAreClosedAndAWorkerStillGetsIn) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  ChildProcess coordinator;
  constexpr int kMax = 20;
  constexpr int kStatusReserve = 64;  // kept beyond --max-connections (coordinator.cpp)
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", true,
                        {"--max-connections", std::to_string(kMax)});
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  // 150 peers that finish the ZeroMQ handshake and then say nothing, held open: they are not
  // silent (the descriptor guard's case), and each costs libzmq about 27 kB.
  constexpr int kPeers = 150;
  // A connection past the limit may be reset before its handshake is over: counted all the same.
  std::vector<std::unique_ptr<RawZmtpPeer>> peers;
  int handshaken = 0;
  for (int p = 0; p < kPeers; ++p) {
    peers.push_back(std::make_unique<RawZmtpPeer>(tcp_port(endpoint)));
    if (peers.back()->handshaken()) ++handshaken;
  }
  EXPECT_GE(handshaken, kMax);
  std::this_thread::sleep_for(std::chrono::seconds(1));
  const nlohmann::json status = live_status(endpoint, dir.path());
  EXPECT_GE(status["rejected_frames"]["connections_beyond_limit"].get<int>(), kPeers - kMax - kStatusReserve)
      << status.dump();
  // The status client itself is one of them.
  EXPECT_LE(status["connections"].get<int>(), kMax + kStatusReserve + 1) << status.dump();
  a_worker_finishes_the_study(coordinator, endpoint, db, dir.path(), 3);
}

// The measure must not drift: what a peer sends and the coordinator reads is subtracted to
// the byte, in clear text and under CURVE (33 bytes more a frame), or a worker that has sent
// a million messages would one day look like a hoarder.
TEST(BufferedMemory, WhatIsReadIsSubtractedToTheByteInClearAndUnderCurve) {
  for (const bool curve : {false, true}) {
    SCOPED_TRACE(curve ? "CURVE" : "clear text");
    TempDir dir;
    const fs::path db = stored_study(dir.path(), 1);
    std::vector<std::string> coordinator_args, client_args;
    proto::CurveClientKeys client_keys;
    if (curve) {
      for (const char* name : {"coordinator", "worker"})
        ASSERT_EQ(run_vivfarm({"keys", "new", (dir.path() / name).string()}, dir.path() / "keys.log",
                              std::chrono::seconds(30)),
                  0);
      coordinator_args = {"--key", (dir.path() / "coordinator.key").string(), "--authorized-keys",
                          (dir.path() / "worker.pub").string()};
      client_args = {"--server-key", (dir.path() / "coordinator.pub").string(), "--key",
                     (dir.path() / "worker.key").string()};
      auto keys = proto::read_client_keys(client_args[1], client_args[3]);
      ASSERT_TRUE(keys) << keys.error().message;
      client_keys = *keys;
    }
    ChildProcess coordinator;
    const std::string endpoint = start_coordinator(coordinator, db, "tcp://127.0.0.1:*",
                                                   dir.path() / "coordinator.log", false, coordinator_args);
    ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
    zmq::context_t context(1);
    zmq::socket_t peer(context, zmq::socket_type::dealer);
    peer.set(zmq::sockopt::linger, 0);
    peer.set(zmq::sockopt::sndhwm, 0);  // every frame is sent, none dropped at this end
    ASSERT_TRUE(proto::apply_curve_client(peer.handle(), client_keys));
    peer.connect(endpoint);
    // Small frames (a one-byte size on the wire) and larger ones (eight), 21,000 in all.
    constexpr int kHeartbeats = 20000, kGarbage = 1000;
    wire::Envelope heartbeat = proto::make_envelope();
    heartbeat.mutable_heartbeat();
    const std::string beat = proto::encode_frame(heartbeat);
    for (int i = 0; i < kHeartbeats; ++i) ASSERT_TRUE(peer.send(zmq::buffer(beat)));
    const std::string garbage(1000, 'g');
    for (int i = 0; i < kGarbage; ++i) ASSERT_TRUE(peer.send(zmq::buffer(garbage)));
    nlohmann::json status;
    ASSERT_TRUE(wait_for(
        "the coordinator to read every frame",
        [&] {
          status = live_status(endpoint, dir.path(), client_args);
          return status.is_object() && status["rejected_frames"]["malformed"].get<int>() == kGarbage;
        },
        std::chrono::seconds(60)))
        << status.dump();
    // What is left is the two connections' handshakes (a greeting of 64 bytes and READY, or
    // CURVE's HELLO, WELCOME-answering INITIATE and metadata): a few hundred bytes each. One
    // byte a frame miscounted would be 21,000.
    EXPECT_LT(status["buffered_bytes"].get<std::uint64_t>(), 2u * 1024u) << status.dump();
    EXPECT_EQ(status["rejected_frames"]["hoarding_connections"].get<int>(), 0);
    std::printf("%s: %llu bytes held for 2 connections after 21,000 frames\n", curve ? "CURVE" : "clear",
                static_cast<unsigned long long>(status["buffered_bytes"].get<std::uint64_t>()));
    coordinator.signal(SIGTERM);
    EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
  }
}

}  // namespace
}  // namespace vivfarm::farm_test
