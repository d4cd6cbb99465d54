// Encryption and admission (docs/protocol.md, "Keys"): `vivfarm keys new` writes libzmq's own
// CURVE key pairs; a coordinator with keys admits only listed keys, so a worker without keys, with
// a wrong coordinator key or with an unlisted key gets no case and records nothing; a plain
// (NULL mechanism) ZMTP peer cannot complete a handshake; a relay between a worker and the
// coordinator sees none of the cases' text; and a coordinator without keys refuses to serve
// anything but loopback unless told --insecure.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>

#include <zmq.h>
#include <nlohmann/json.hpp>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "proto/curve_keys.hpp"
#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/loopback_tcp.hpp"
#include "tests/farm/raw_peer.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kStudyBound = std::chrono::seconds(180);

// A coordinator's key pair, a worker's listed one and a stranger's, made by `vivfarm keys new`.
struct FarmKeys {
  explicit FarmKeys(const fs::path& folder) : dir(folder) {
    for (const char* name : {"coordinator", "worker", "stranger"})
      EXPECT_EQ(
          run_vivfarm({"keys", "new", (dir / name).string()}, dir / "keys.log", std::chrono::seconds(30)), 0)
          << file_text(dir / "keys.log");
    fs::copy_file(dir / "worker.pub", dir / "authorized_keys");
  }
  std::vector<std::string> coordinator_args() const {
    return {"--key", (dir / "coordinator.key").string(), "--authorized-keys",
            (dir / "authorized_keys").string()};
  }
  std::vector<std::string> client_args(const std::string& server = "coordinator",
                                       const std::string& own = "worker") const {
    return {"--server-key", (dir / (server + ".pub")).string(), "--key", (dir / (own + ".key")).string()};
  }
  proto::CurveClientKeys client(const std::string& own = "worker") const {
    auto keys = proto::read_client_keys((dir / "coordinator.pub").string(), (dir / (own + ".key")).string());
    EXPECT_TRUE(keys) << keys.error().message;
    return keys ? *keys : proto::CurveClientKeys{};
  }
  fs::path dir;
};

nlohmann::json live_status(const std::string& endpoint, const std::vector<std::string>& keys,
                           const fs::path& out) {
  std::vector<std::string> args{"status", "--connect", endpoint, "--json"};
  args.insert(args.end(), keys.begin(), keys.end());
  if (run_vivfarm(args, out, std::chrono::seconds(30)) != 0) return {};
  return nlohmann::json::parse(file_text(out), nullptr, false);
}

TEST(CurveKeys, KeysNewWritesAPrivateZ85PairThatLibzmqReads) {
  TempDir dir;
  const fs::path prefix = dir.path() / "node";
  ASSERT_EQ(run_vivfarm({"keys", "new", prefix.string()}, dir.path() / "keys.log", std::chrono::seconds(30)),
            0)
      << file_text(dir.path() / "keys.log");
  for (const char* ext : {".key", ".pub"}) {
    struct stat st {};
    ASSERT_EQ(stat((prefix.string() + ext).c_str(), &st), 0) << ext;
    EXPECT_EQ(st.st_mode & 0777, 0600u) << ext;
  }
  auto pair = proto::read_secret_key_file(prefix.string() + ".key");
  ASSERT_TRUE(pair) << pair.error().message;
  auto pub = proto::read_public_key_file(prefix.string() + ".pub");
  ASSERT_TRUE(pub) << pub.error().message;
  EXPECT_EQ(pub->size(), 40u);  // Z85 of 32 bytes
  // The public key file holds the secret's own public key, as libzmq derives it.
  char derived[41] = {0};
  ASSERT_EQ(zmq_curve_public(derived, pair->secret_key.c_str()), 0);
  EXPECT_EQ(*pub, std::string(derived));
  // A second run does not replace them; a secret key others can read is refused.
  EXPECT_NE(run_vivfarm({"keys", "new", prefix.string()}, dir.path() / "again.log", std::chrono::seconds(30)),
            0);
  chmod((prefix.string() + ".key").c_str(), 0644);
  EXPECT_FALSE(proto::read_secret_key_file(prefix.string() + ".key"));
}

TEST(CurveKeys, ACoordinatorBeyondLoopbackWithoutKeysRefusesToStartNamingInsecure) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  for (const std::string& bind : std::vector<std::string>{"tcp://*:*", "tcp://0.0.0.0:*"}) {
    ChildProcess refused({"coordinator", "--db", db.string(), "--bind", bind}, dir.path() / "refused.log");
    auto code = refused.wait_for(std::chrono::seconds(30));
    ASSERT_TRUE(code.has_value()) << bind << " was served\n" << refused.log_text();
    EXPECT_EQ(*code, 2) << refused.log_text();
    EXPECT_NE(refused.log_text().find("--insecure"), std::string::npos) << refused.log_text();
    EXPECT_NE(refused.log_text().find("clear text"), std::string::npos) << refused.log_text();
  }
  // Told so, it serves in clear (and says so); loopback needs nothing.
  for (const std::vector<std::string>& more :
       {std::vector<std::string>{"--insecure"}, std::vector<std::string>{}}) {
    ChildProcess coordinator;
    const std::string bind = more.empty() ? "tcp://127.0.0.1:*" : "tcp://*:*";
    const std::string endpoint =
        start_coordinator(coordinator, db, bind, dir.path() / "served.log", false, more);
    EXPECT_FALSE(endpoint.empty()) << bind << "\n" << coordinator.log_text();
    coordinator.signal(SIGTERM);
    EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
  }
  EXPECT_NE(file_text(dir.path() / "served.log").find("in clear text"), std::string::npos);
}

TEST(CurveAdmission, WorkersWithoutAListedKeyGetNoCaseAndCannotSubmit) {
  TempDir dir;
  const FarmKeys keys(dir.path());
  const fs::path db = stored_study(dir.path(), 4);
  ChildProcess coordinator;
  const std::string endpoint = start_coordinator(
      coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", true, keys.coordinator_args());
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();

  // No keys; the right keys but the coordinator's public key wrong; a key not listed.
  ChildProcess plain({"worker", "--connect", endpoint, "--name", "plain"}, dir.path() / "plain.log");
  std::vector<std::string> wrong_server{"worker", "--connect", endpoint, "--name", "wrong-server"};
  for (const std::string& a : keys.client_args("stranger", "worker")) wrong_server.push_back(a);
  ChildProcess wrong(wrong_server, dir.path() / "wrong.log");
  std::vector<std::string> unlisted_args{"worker", "--connect", endpoint, "--name", "unlisted"};
  for (const std::string& a : keys.client_args("coordinator", "stranger")) unlisted_args.push_back(a);
  ChildProcess unlisted(unlisted_args, dir.path() / "unlisted.log");
  // And a hand-made peer in clear that claims results it was never given, for the study's
  // own key (as a listed client reads it in the live status).
  zmq::context_t context(1);
  RawPeer reader(context, endpoint, keys.client());
  wire::Envelope request = proto::make_envelope();
  request.mutable_status_request();
  reader.send(request);
  const auto reply = reader.next(wire::Envelope::kStatusReply, std::chrono::seconds(10));
  ASSERT_TRUE(reply.has_value()) << coordinator.log_text();
  const std::string study_key = reply->status_reply().study_key();
  RawPeer forger(context, endpoint);
  forger.ready("forger", 10);
  for (std::int64_t id = 0; id <= 4; ++id) forger.send(ok_outcome(study_key, id, 1));

  // Each refused worker has given up twice on a coordinator that never answered it (a
  // session is kPeerTimeout, 2 s, without a word): it would have had its cases by then.
  const auto count = [](const std::string& text, const std::string& what) {
    std::size_t n = 0;
    for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
    return n;
  };
  for (ChildProcess* refused : {&plain, &wrong, &unlisted}) {
    EXPECT_TRUE(wait_for(
        "a refused worker to give up twice",
        [&] { return count(refused->log_text(), "reconnecting in") >= 2; }, std::chrono::seconds(60)))
        << refused->log_text();
  }
  const storage::StudySnapshot study = read_study(db);
  for (const auto& c : study.cases) {
    EXPECT_EQ(c.state, storage::CaseState::pending) << "case " << c.definition.id;
    EXPECT_EQ(c.attempts, 0) << "case " << c.definition.id << " was leased";
  }
  EXPECT_TRUE(study.results.empty());
  EXPECT_FALSE(forger.next(wire::Envelope::kAssignment, std::chrono::milliseconds(100)).has_value());
  const nlohmann::json status = live_status(endpoint, keys.client_args(), dir.path() / "status.json");
  ASSERT_TRUE(status.is_object()) << file_text(dir.path() / "status.json");
  EXPECT_EQ(status["workers_alive"], 0);
  EXPECT_GE(status["rejected_frames"]["refused_keys"].get<int>(), 1);  // the unlisted key, at least once
  // A status client without keys is not answered either.
  EXPECT_NE(run_vivfarm({"status", "--connect", endpoint, "--timeout", "1"}, dir.path() / "plain-status.log",
                        std::chrono::seconds(30)),
            0);
  EXPECT_NE(coordinator.log_text().find("is not in the authorized-keys file"), std::string::npos);

  // The listed worker runs the study.
  std::vector<std::string> listed{"worker", "--connect", endpoint, "--name", "listed", "--until-done"};
  for (const std::string& a : keys.client_args()) listed.push_back(a);
  ChildProcess good(listed, dir.path() / "listed.log");
  auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text();
  EXPECT_EQ(*code, 0);
  const storage::StudySnapshot done = read_study(db);
  ASSERT_EQ(done.results.size(), 5u);
  for (const auto& r : done.results) EXPECT_EQ(r.worker, "listed");
}

// The 64-byte ZMTP 3.0 greeting (rfc.zeromq.org/spec/23): signature, version, mechanism.
std::string zmtp_greeting(const std::string& mechanism) {
  std::string g(64, '\0');
  g[0] = '\xff';
  g[9] = '\x7f';
  g[10] = 3;
  g[11] = 0;
  g.replace(12, mechanism.size(), mechanism);
  return g;
}

TEST(CurveAdmission, APlainZmtpPeerCannotCompleteAHandshake) {
  TempDir dir;
  const FarmKeys keys(dir.path());
  const fs::path db = stored_study(dir.path(), 1);
  ChildProcess coordinator;
  const std::string endpoint = start_coordinator(
      coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false, keys.coordinator_args());
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  const int fd = connect_loopback(tcp_port(endpoint));
  ASSERT_GE(fd, 0);
  timeval tv{10, 0};
  setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const std::string hello = zmtp_greeting("NULL");
  // The signature and major version first: the coordinator answers with its whole greeting.
  ASSERT_EQ(write(fd, hello.data(), 11), 11);
  std::string greeting;
  char buf[4096];
  while (greeting.size() < 64) {
    const ssize_t n = read(fd, buf, 64 - greeting.size());
    if (n <= 0) break;
    greeting.append(buf, static_cast<std::size_t>(n));
  }
  ASSERT_EQ(greeting.size(), 64u);
  EXPECT_EQ(greeting.substr(12, 5), "CURVE");
  // The rest of a NULL greeting, and NULL's READY command (flags 0x04, size, "\x05READY",
  // Socket-Type DEALER): the coordinator closes without a READY of its own.
  ASSERT_EQ(write(fd, hello.data() + 11, 53), 53);
  const std::string body =
      std::string("\x05READY") + std::string("\x0bSocket-Type\x00\x00\x00\x06", 16) + "DEALER";
  const std::string ready = std::string("\x04") + static_cast<char>(body.size()) + body;
  (void)!write(fd, ready.data(), ready.size());
  std::string got;
  bool closed = false;
  for (;;) {
    const ssize_t n = read(fd, buf, sizeof buf);
    if (n <= 0) {
      closed = n == 0 || errno == ECONNRESET;  // not the 10 s bound
      break;
    }
    got.append(buf, static_cast<std::size_t>(n));
  }
  close(fd);
  EXPECT_TRUE(closed);
  EXPECT_EQ(got.find("READY"), std::string::npos);
  const nlohmann::json status = live_status(endpoint, keys.client_args(), dir.path() / "status.json");
  EXPECT_EQ(status["workers_alive"], 0);
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
}

// A TCP relay on 127.0.0.1 that forwards every connection to `target` and keeps every byte.
class Relay {
 public:
  explicit Relay(int target) : target_(target) {
    listener_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof address;
    // A relay that cannot listen would make the test's observations meaningless: it fails.
    if (bind(listener_, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
        listen(listener_, 16) != 0 ||
        getsockname(listener_, reinterpret_cast<sockaddr*>(&address), &len) != 0)
      throw std::runtime_error("relay: cannot listen on 127.0.0.1");
    port_ = ntohs(address.sin_port);
    thread_ = std::thread([this] { pump(); });
  }
  ~Relay() {
    stop_ = true;
    thread_.join();
    close(listener_);
  }
  std::string endpoint() const { return "tcp://127.0.0.1:" + std::to_string(port_); }
  std::string seen() {
    std::lock_guard<std::mutex> lock(mutex_);
    return seen_;
  }

 private:
  void pump() {
    struct Leg {
      int from, to;
      bool open;
    };
    std::vector<Leg> legs;  // both ways of every connection
    while (!stop_) {
      std::vector<pollfd> fds{{listener_, POLLIN, 0}};
      std::vector<std::size_t> which;
      for (std::size_t i = 0; i < legs.size(); ++i) {
        if (!legs[i].open) continue;
        fds.push_back({legs[i].from, POLLIN, 0});
        which.push_back(i);
      }
      if (::poll(fds.data(), fds.size(), 50) <= 0) continue;
      if (fds[0].revents & POLLIN) {
        const int in = accept(listener_, nullptr, nullptr);
        const int out = connect_loopback(target_);
        if (in >= 0 && out >= 0) {
          legs.push_back({in, out, true});
          legs.push_back({out, in, true});
        }
      }
      for (std::size_t k = 1; k < fds.size(); ++k) {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Leg& leg = legs[which[k - 1]];
        char buf[65536];
        const ssize_t n = read(leg.from, buf, sizeof buf);
        if (n <= 0) {
          // One side closed: so does the relay, both ways, as a TCP proxy would.
          for (Leg& l : legs)
            if (l.from == leg.from || l.from == leg.to) l.open = false;
          shutdown(leg.to, SHUT_RDWR);
          continue;
        }
        (void)!send(leg.to, buf, static_cast<std::size_t>(n), MSG_NOSIGNAL);
        std::lock_guard<std::mutex> lock(mutex_);
        seen_.append(buf, static_cast<std::size_t>(n));
      }
    }
    for (const Leg& l : legs) close(l.from);
  }

  int target_, listener_ = -1, port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
  std::mutex mutex_;
  std::string seen_;
};

// What a relay sees of a whole study, run by one worker through it, with keys or without.
std::string relayed_study(const fs::path& dir, const FarmKeys* keys) {
  const fs::path db = stored_study(dir, 2, keys ? "curve.db" : "clear.db");
  ChildProcess coordinator;
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir / "coordinator.log", true,
                        keys ? keys->coordinator_args() : std::vector<std::string>{});
  EXPECT_FALSE(endpoint.empty()) << coordinator.log_text();
  Relay relay(tcp_port(endpoint));
  std::vector<std::string> args{"worker", "--connect", relay.endpoint(), "--until-done"};
  if (keys)
    for (const std::string& a : keys->client_args()) args.push_back(a);
  ChildProcess worker(args, dir / "worker.log");
  auto code = coordinator.wait_for(kStudyBound);
  EXPECT_TRUE(code.has_value()) << coordinator.log_text() << worker.log_text();
  EXPECT_EQ(read_study(db).results.size(), 3u) << worker.log_text();
  return relay.seen();
}

TEST(CurveAdmission, ARelayBetweenWorkerAndCoordinatorSeesNoneOfTheCasesText) {
  TempDir dir;
  const FarmKeys keys(dir.path());
  setenv("VIVFARM_TOKEN", "relay-test-token-5f3a9c", 1);
  const std::string deck = file_text(fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat");
  const std::string deck_line = deck.substr(deck.find("LINE TYPES"), 40);
  // Text every case carries: an override's path, the deck, the run settings, the token.
  const std::vector<std::string> secrets{"point.3.mass", deck_line, "\"t_end\"", "relay-test-token-5f3a9c"};
  // Without keys the relay reads all of it (so the relay does see the traffic)...
  const std::string clear = relayed_study(dir.path(), nullptr);
  for (const std::string& s : secrets) EXPECT_NE(clear.find(s), std::string::npos) << s;
  // ...with keys, none, though as many bytes pass.
  const std::string curve = relayed_study(dir.path(), &keys);
  EXPECT_GT(curve.size(), clear.size() / 2);
  for (const std::string& s : secrets) EXPECT_EQ(curve.find(s), std::string::npos) << s;
  unsetenv("VIVFARM_TOKEN");
}

}  // namespace
}  // namespace vivfarm::farm_test
