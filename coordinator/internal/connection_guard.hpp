// Internal to coordinator/: keeps connections that never speak from locking everyone out.
// Every TCP connection holds one file descriptor. libzmq closes a connection whose ZeroMQ
// handshake has not finished within ZMQ_HANDSHAKE_IVL, but a peer opening connections
// faster than that, and sending nothing on them, could still take every descriptor the
// process may open: then no worker and no status client gets in. The guard watches the
// ROUTER's connections (a libzmq socket monitor) and, when they come within `reserve` of
// the descriptor limit, closes the oldest ones that have received no byte at all for
// kSilentGraceMs; a connection that has said anything (a ZeroMQ greeting) is never closed.
// So `reserve` descriptors stay free for a worker or a status client to get in. One thread.
#pragma once

#include <sys/socket.h>
#include <cstdint>
#include <string>
#include <unordered_map>

#include <zmq.hpp>

#include "base/expected.hpp"
#include "coordinator/scheduling_policy.hpp"

namespace vivfarm::coordinator {

// The process's open-file limit, its soft limit raised to the hard one where allowed.
struct DescriptorLimit {
  std::uint64_t before = 0;  // the soft limit found
  std::uint64_t now = 0;     // the soft limit after raising it
};
DescriptorLimit raise_descriptor_limit();

class ConnectionGuard {
 public:
  // Starts watching `router` (before it binds). `limit`: the descriptors the process may open.
  static Expected<ConnectionGuard> watch(zmq::context_t& context, zmq::socket_t& router, std::uint64_t limit,
                                         std::uint64_t reserve);
  ConnectionGuard() = default;

  // The monitor's socket, for the loop's poll.
  zmq::socket_t& events() { return monitor_; }
  // Reads every waiting connection event.
  void drain(TimeMs now);
  // Closes silent connections while the open ones are within the reserve of the limit;
  // returns how many it closed.
  std::size_t shed_if_crowded(TimeMs now);

  std::size_t open_connections() const { return open_.size(); }
  std::uint64_t closed_silent() const { return closed_silent_; }
  std::uint64_t capacity() const { return limit_ > reserve_ ? limit_ - reserve_ : 0; }

  // Silent this long (ms) before a connection may be closed to make room.
  static constexpr TimeMs kSilentGraceMs = 250;

 private:
  struct Accepted {
    TimeMs at = 0;
    sockaddr_storage peer{};
    socklen_t peer_len = 0;
    bool spoke = false;  // bytes have come on it
  };

  zmq::socket_t monitor_;
  std::unordered_map<int, Accepted> open_;  // descriptor -> when, and from whom
  std::uint64_t limit_ = 0, reserve_ = 0;
  std::uint64_t closed_silent_ = 0;
};

}  // namespace vivfarm::coordinator
