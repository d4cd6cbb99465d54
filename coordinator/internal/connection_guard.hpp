// Internal to coordinator/: keeps connections that never speak from locking everyone out.
// Every TCP connection holds one file descriptor. libzmq closes a connection whose ZeroMQ
// handshake has not finished within ZMQ_HANDSHAKE_IVL, but a peer opening connections
// faster than that, and sending nothing on them, could still take every descriptor the
// process may open: then no worker and no status client gets in. The guard watches the
// ROUTER's connections (a libzmq socket monitor) and, when they come within `reserve` of
// the descriptor limit, closes the oldest ones that have received no byte at all for
// kSilentGraceMs; a connection that has said anything (a ZeroMQ greeting) is never closed.
// So `reserve` descriptors stay free for a worker or a status client to get in.
//
// It also bounds what libzmq holds for the coordinator in all. libzmq stops reading a
// connection once ZMQ_RCVHWM messages wait, but it counts whole messages: the frames of a
// multipart message that never ends are all kept, unseen by the loop, without limit (one
// connection sending 60 KiB frames with the "more" flag took the coordinator from 25 to
// 200 MiB in 3,000 frames). For each connection the guard knows the bytes TCP delivered to
// libzmq (TCP_INFO's bytes received less what still waits in the kernel, SIOCINQ) and the
// wire bytes of the frames the loop has taken from it (delivered(), by the frames'
// ZMQ_SRCFD): the difference is what libzmq holds for it. A connection holding more than
// ZMQ_RCVHWM messages could (kMaxHeldPerConnection) is closed, and while all together hold
// more than the budget, the connection holding most. And beyond `max_connections` (each
// costs libzmq about 27 kB even when idle) the newest connections are closed. One thread.
#pragma once

#include <sys/socket.h>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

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
  // `max_connections`: connections served at most (0: as many as the descriptors allow);
  // `budget_bytes`: what libzmq may hold, unread, for all connections together; `curve`:
  // whether frames arrive in CURVE's MESSAGE commands (33 bytes more each).
  static Expected<ConnectionGuard> watch(zmq::context_t& context, zmq::socket_t& router, std::uint64_t limit,
                                         std::uint64_t reserve, std::uint64_t max_connections,
                                         std::uint64_t budget_bytes, bool curve);
  ConnectionGuard() = default;

  // The monitor's socket, for the loop's poll.
  zmq::socket_t& events() { return monitor_; }
  // Reads every waiting connection event.
  void drain(TimeMs now);
  // Closes silent connections while the open ones are within the reserve of the limit;
  // returns how many it closed.
  std::size_t shed_if_crowded(TimeMs now);
  // Closes connections beyond max_connections plus the status clients' reserve: first those
  // that have sent no message for kSilentGraceMs, then the newest; returns how many.
  std::size_t shed_beyond_ceiling(TimeMs now);
  // The loop took `frames` (payload frames, not the routing id) from the connection of
  // descriptor `fd` (the frames' ZMQ_SRCFD; negative: not a TCP connection, ignored).
  void delivered(int fd, const std::vector<zmq::message_t>& frames);
  // At most every kHoardCheckMs: closes connections for which libzmq holds more than one
  // connection may, then, while all hold more than the budget, the one holding most.
  // Returns how many it closed.
  std::size_t shed_hoarders(TimeMs now);

  std::size_t open_connections() const { return open_.size(); }
  std::uint64_t closed_silent() const { return closed_silent_; }
  std::uint64_t closed_hoarding() const { return closed_hoarding_; }
  std::uint64_t closed_beyond_ceiling() const { return closed_beyond_ceiling_; }
  // Connections past which silent ones are closed: the descriptor limit less the reserve, or
  // max_connections if lower.
  std::uint64_t capacity() const;
  // Connections past which the newest are closed, whatever they said: max_connections plus
  // the status clients' reserve (none but the descriptor limit when max_connections is 0).
  std::uint64_t ceiling() const;
  std::uint64_t budget_bytes() const { return budget_bytes_; }
  // What libzmq held, unread, for all connections at the last check (bytes).
  std::uint64_t held_bytes() const { return held_bytes_; }

  // Silent this long (ms) before a connection may be closed to make room.
  static constexpr TimeMs kSilentGraceMs = 250;
  // How often shed_hoarders() measures (two system calls per connection).
  static constexpr TimeMs kHoardCheckMs = 20;
  // What libzmq may hold for one connection that keeps the protocol: ZMQ_RCVHWM messages
  // of at most ZMQ_MAXMSGSIZE each, one more being read, and its handshake.
  static std::uint64_t max_held_per_connection();

 private:
  struct Accepted {
    TimeMs at = 0;
    sockaddr_storage peer{};
    socklen_t peer_len = 0;
    bool spoke = false;           // bytes have come on it
    std::uint64_t delivered = 0;  // wire bytes of the frames the loop has taken from it
    std::uint64_t sequence = 0;   // order of acceptance
  };

  // Resets the connection on `fd` if the descriptor is still the one accepted (not closed,
  // its number not taken by another), and forgets it either way; true if it was reset.
  bool close_if_ours(int fd);

  zmq::socket_t monitor_;
  std::unordered_map<int, Accepted> open_;  // descriptor -> when, and from whom
  std::uint64_t limit_ = 0, reserve_ = 0, status_reserve_ = 0, max_connections_ = 0;
  std::uint64_t budget_bytes_ = 0, held_bytes_ = 0;
  bool curve_ = false;
  std::uint64_t accepted_ = 0;
  TimeMs next_hoard_check_ = 0;
  std::uint64_t closed_silent_ = 0, closed_hoarding_ = 0, closed_beyond_ceiling_ = 0;
};

}  // namespace vivfarm::coordinator
