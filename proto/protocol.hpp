// Protocol constants shared by the coordinator, the workers and status
// clients. One place, so both sides agree (docs/protocol.md explains each).
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace vivfarm::proto {

// Bumped on any change of meaning in proto/vivfarm.proto.
// 2: Ready.token and REFUSAL_UNAUTHORIZED (a version-1 worker would not stop when refused).
// 3: CaseAssignment.settings_json replaces the RunSettings message; any number of sensors.
// 4: CaseStarted (a lost worker charges only the cases it had started); outcomes only from
//    the lease holder.
inline constexpr std::uint32_t kProtocolVersion = 4;

// Both sides send a heartbeat when they have sent nothing else for this long.
inline constexpr std::chrono::milliseconds kHeartbeatInterval{500};
// A peer silent for kHeartbeatInterval * kHeartbeatLiveness is taken as gone:
// the coordinator drops the worker and re-queues its cases; the worker
// recreates its socket and reconnects.
inline constexpr int kHeartbeatLiveness = 4;
inline constexpr std::chrono::milliseconds kPeerTimeout = kHeartbeatInterval * kHeartbeatLiveness;

// Worker reconnect back-off: doubles from min to max, reset by any message
// from the coordinator.
inline constexpr std::chrono::milliseconds kReconnectBackoffMin{100};
inline constexpr std::chrono::milliseconds kReconnectBackoffMax{4000};

// Largest payload frame a worker or status client accepts from its coordinator (the biggest
// legitimate one is a TextReply carrying a current file). Larger frames are rejected.
inline constexpr std::size_t kMaxFrameBytes = std::size_t{16} << 20;
// libzmq's own cap (ZMQ_MAXMSGSIZE) on those sockets: beyond it the transport closes the
// connection before the frame is read.
inline constexpr std::int64_t kTransportMaxMessageBytes = std::int64_t{4} * kMaxFrameBytes;

// Largest frame the coordinator accepts from a peer. Everything a peer sends it is small: an
// outcome of 4,000 sensors with a kilobyte of message is about 40 kB. Larger frames are
// refused and counted as oversized...
inline constexpr std::size_t kMaxPeerFrameBytes = std::size_t{64} << 10;
// ...up to the coordinator's ZMQ_MAXMSGSIZE, beyond which libzmq closes the connection as
// soon as a frame's header announces the size: no such frame is ever held in memory.
inline constexpr std::int64_t kPeerTransportMaxBytes = std::int64_t{2} * kMaxPeerFrameBytes;
// Messages libzmq queues per peer for the coordinator (ZMQ_RCVHWM) before it stops reading
// that connection (TCP then holds the sender back; nothing is dropped): with
// kPeerTransportMaxBytes, about 4 MiB per connection even if the coordinator's loop stalled.
// libzmq counts whole messages, not frames, so the coordinator also measures what it holds
// per connection and in all (coordinator/internal/connection_guard.hpp). A worker has a
// Ready, a heartbeat and one outcome per job in flight; one of more than 30 jobs is held
// back a moment, not refused.
inline constexpr int kPeerQueueMessages = 32;
// Connections a coordinator serves by default (`--max-connections`): one per worker process
// and status client. Each costs libzmq about 27 kB even idle.
inline constexpr std::uint64_t kDefaultMaxConnections = 4096;
// What libzmq may hold, unread, for all of a coordinator's connections together by default
// (`--max-buffered-mib`): peers that keep the protocol send messages of a few hundred bytes,
// so 4,096 workers with 32 messages each waiting hold about 40 MiB.
inline constexpr std::uint64_t kDefaultBufferedBudgetBytes = std::uint64_t{128} << 20;

// A tcp endpoint with an IPv6 host (tcp://[::1]:5555): ZeroMQ takes it only on a socket with
// its IPV6 option set, which is off by default (IPv4 only).
inline bool is_ipv6_endpoint(const std::string& endpoint) { return endpoint.rfind("tcp://[", 0) == 0; }

// Default cases a worker keeps beyond its solver threads, so a thread never
// waits a round trip for its next case.
inline constexpr int kDefaultPrefetch = 1;

// Default wall-time limit of one case on a worker (s), and the grace the
// coordinator adds before it takes a lease as lost.
inline constexpr double kDefaultCaseWallLimitS = 3600.0;
inline constexpr std::chrono::milliseconds kLeaseGrace{30000};

}  // namespace vivfarm::proto
