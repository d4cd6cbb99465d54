// The coordinator: one ROUTER socket serving workers and status clients from
// one study database. It owns the database as its only writer; it commits
// every outcome (in batches) before it acknowledges it, keeps the Pareto
// front current, and resumes a study where it stopped. docs/protocol.md.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "coordinator/scheduling_policy.hpp"
#include "proto/curve_keys.hpp"
#include "proto/protocol.hpp"
#include "proto/vivfarm.pb.h"
#include "storage/study_db.hpp"

namespace vivfarm::coordinator {

struct CoordinatorConfig {
  std::string db_path;
  // tcp://HOST:PORT; a port of * binds any free port (endpoint() tells which).
  std::string bind = "tcp://127.0.0.1:5555";
  SchedulingPolicy policy;  // lease_duration_ms is derived from case_wall_limit_s
  double case_wall_limit_s = proto::kDefaultCaseWallLimitS;  // s, 0 = none
  bool exit_when_done = false;  // return from run() once every case has an outcome...
  // ...and this long has passed since, telling every worker that shows up
  // (one in its reconnect back-off is back within peer timeout + max back-off).
  std::int64_t farewell_ms = (proto::kPeerTimeout + proto::kReconnectBackoffMax).count();
  std::size_t max_messages_per_commit = 2048;  // bounds a batch (and the ack delay)
  storage::Durability durability = storage::Durability::process_crash;
  // A shared secret: when set, only a worker whose Ready carries it is given cases, and
  // outcomes, credit and text requests from any other peer are not taken (it is asked to
  // rejoin). "" = any worker that can reach the endpoint may join.
  std::string token;
  // CURVE (docs/protocol.md, "Keys"): with a secret key the coordinator serves encrypted, and
  // admits only peers (workers and status clients alike) whose public key is listed. Without
  // one it speaks in clear, which it does only on a loopback endpoint unless allow_insecure.
  std::string curve_secret_key;  // Z85; "" = clear text
  std::vector<proto::AuthorizedKey> authorized_keys;
  bool allow_insecure = false;  // serve in clear on an endpoint other peers can reach
  // Connections served at most, beyond a reserve of 64 for status clients (0: as many as the
  // descriptors allow), and what libzmq may hold unread for all of them (ConnectionGuard).
  std::uint64_t max_connections = proto::kDefaultMaxConnections;
  std::uint64_t max_buffered_bytes = proto::kDefaultBufferedBudgetBytes;
};

// Whether `endpoint` is reachable from this host only: tcp on 127.0.0.0/8, [::1], localhost or
// the interface lo; ipc and inproc.
bool loopback_endpoint(const std::string& endpoint);

// Frames refused since start, by reason (also in the live status).
struct RejectedFrames {
  std::uint64_t malformed = 0;
  std::uint64_t oversized = 0;
  std::uint64_t wrong_version = 0;
  std::uint64_t unexpected = 0;
  std::uint64_t unauthorized = 0;
  std::uint64_t refused_keys = 0;          // handshakes of keys not in the authorized-keys file
  std::uint64_t outcomes_not_held = 0;     // outcomes for a case or lease the peer did not hold
  std::uint64_t outcomes_invalid = 0;      // results whose metrics are not finite, negative P2P, wrong shape
  std::uint64_t silent_connections = 0;    // closed near the descriptor limit, having sent nothing
  std::uint64_t hoarding_connections = 0;  // closed: libzmq held more of theirs than allowed
  std::uint64_t connections_beyond_limit = 0;  // closed: newer than the max_connections served
  std::uint64_t total() const {
    return malformed + oversized + wrong_version + unexpected + unauthorized + refused_keys +
           outcomes_not_held + outcomes_invalid + silent_connections + hoarding_connections +
           connections_beyond_limit;
  }
};

class Coordinator {
 public:
  // Opens the study as its writer (refused while another coordinator holds
  // it), voids the leases of a previous coordinator, rebuilds the front from
  // the recorded results and binds the socket.
  static Expected<Coordinator> open(const CoordinatorConfig& config);

  Coordinator(Coordinator&&) noexcept;
  Coordinator& operator=(Coordinator&&) noexcept;
  ~Coordinator();

  // The bound endpoint with its actual port, e.g. tcp://127.0.0.1:40417.
  const std::string& endpoint() const;

  // Serves until `stop` is set or (exit_when_done) the study is complete and
  // the farewell time has passed.
  // Returns an error when the database refuses a commit: nothing uncommitted
  // was acknowledged, and a restart resumes from what is committed.
  Status run(const std::atomic<bool>& stop);

  // The live view (what `vivfarm status --connect` shows). Same thread as run().
  wire::StatusReply status();
  RejectedFrames rejected() const;

 private:
  struct Impl;
  explicit Coordinator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vivfarm::coordinator
