#include "coordinator/internal/connection_guard.hpp"

#include <linux/sockios.h>
#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/ioctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <tuple>
#include <vector>

#include "proto/protocol.hpp"

namespace vivfarm::coordinator {

namespace {

// Descriptors the process holds now (the database, the log, libzmq's own), from /proc.
std::uint64_t descriptors_in_use() {
  std::error_code ec;
  std::uint64_t n = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/fd", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec))
    ++n;
  return n;
}

enum class Standing { Gone, Spoke, Silent };

// Whether `fd` is still the connection accepted from `peer`, and whether any byte has come on it.
Standing standing_of(int fd, const sockaddr_storage& peer, socklen_t peer_len) {
  sockaddr_storage now{};
  socklen_t len = sizeof now;
  if (peer_len == 0 || getpeername(fd, reinterpret_cast<sockaddr*>(&now), &len) != 0) return Standing::Gone;
  if (len != peer_len || std::memcmp(&now, &peer, len) != 0) return Standing::Gone;
  tcp_info info{};
  socklen_t info_len = sizeof info;
  if (getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &info_len) != 0) return Standing::Gone;
  // A kernel too old to count the bytes received (Linux < 4.1): never close anything.
  if (info_len < offsetof(tcp_info, tcpi_bytes_received) + sizeof info.tcpi_bytes_received)
    return Standing::Spoke;
  return info.tcpi_bytes_received == 0 ? Standing::Silent : Standing::Spoke;
}

// The bytes TCP has handed to libzmq on `fd`: those received less those still waiting in the
// kernel. nullopt when it cannot be told (not TCP, closed).
std::optional<std::uint64_t> bytes_read_by_libzmq(int fd) {
  tcp_info info{};
  socklen_t info_len = sizeof info;
  if (getsockopt(fd, IPPROTO_TCP, TCP_INFO, &info, &info_len) != 0) return std::nullopt;
  if (info_len < offsetof(tcp_info, tcpi_bytes_received) + sizeof info.tcpi_bytes_received)
    return std::nullopt;
  int waiting = 0;
  if (ioctl(fd, SIOCINQ, &waiting) != 0 || waiting < 0) return std::nullopt;
  const auto waiting_bytes = static_cast<std::uint64_t>(waiting);
  return info.tcpi_bytes_received > waiting_bytes ? info.tcpi_bytes_received - waiting_bytes : 0;
}

// Ends the connection on `fd` for libzmq to close: with a zero linger, so that its close
// resets it (a plain FIN leaves the peer blocked on a full window for the kernel's FIN
// timeout, a minute, instead of failing at once), unread bytes and all.
void abort_connection(int fd) {
  const linger none{1, 0};
  setsockopt(fd, SOL_SOCKET, SO_LINGER, &none, sizeof none);
  shutdown(fd, SHUT_RDWR);
}

// A ZMTP 3 frame's bytes on the wire: a flags byte, then one size byte up to 255 or eight.
std::uint64_t zmtp_frame_bytes(std::uint64_t body) { return body + (body <= 255 ? 2 : 9); }

// A connection's handshake: the greeting (64 bytes), and READY, or CURVE's HELLO (200),
// INITIATE and its metadata; far above what either takes.
constexpr std::uint64_t kHandshakeAllowance = 4096;

}  // namespace

std::uint64_t ConnectionGuard::max_held_per_connection() {
  const auto message = static_cast<std::uint64_t>(proto::kPeerTransportMaxBytes);
  return static_cast<std::uint64_t>(proto::kPeerQueueMessages + 1) * zmtp_frame_bytes(message + 33) +
         kHandshakeAllowance;
}

std::uint64_t ConnectionGuard::capacity() const {
  const std::uint64_t by_descriptors = limit_ > reserve_ ? limit_ - reserve_ : 0;
  return max_connections_ > 0 ? std::min(by_descriptors, max_connections_) : by_descriptors;
}

std::uint64_t ConnectionGuard::ceiling() const {
  return max_connections_ > 0 ? max_connections_ + status_reserve_
                              : std::numeric_limits<std::uint64_t>::max();
}

DescriptorLimit raise_descriptor_limit() {
  DescriptorLimit out;
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0) return out;
  out.before = out.now = limit.rlim_cur;
  if (limit.rlim_cur < limit.rlim_max) {
    rlimit raised = limit;
    raised.rlim_cur = limit.rlim_max;
    if (setrlimit(RLIMIT_NOFILE, &raised) == 0) out.now = raised.rlim_cur;
  }
  return out;
}

Expected<ConnectionGuard> ConnectionGuard::watch(zmq::context_t& context, zmq::socket_t& router,
                                                 std::uint64_t limit, std::uint64_t reserve,
                                                 std::uint64_t max_connections, std::uint64_t budget_bytes,
                                                 bool curve) {
  ConnectionGuard guard;
  const std::string endpoint =
      "inproc://vivfarm-connections-" +
      std::to_string(reinterpret_cast<std::uintptr_t>(static_cast<void*>(router.handle())));
  if (zmq_socket_monitor(router.handle(), endpoint.c_str(),
                         ZMQ_EVENT_ACCEPTED | ZMQ_EVENT_DISCONNECTED | ZMQ_EVENT_CLOSED) != 0)
    return Error{std::string("coordinator: cannot watch its connections: ") + zmq_strerror(zmq_errno())};
  guard.monitor_ = zmq::socket_t(context, zmq::socket_type::pair);
  guard.monitor_.set(zmq::sockopt::linger, 0);
  guard.monitor_.connect(endpoint);
  guard.limit_ = limit;
  // What the process holds already counts against the limit too.
  guard.reserve_ = reserve + descriptors_in_use();
  guard.status_reserve_ = reserve;
  guard.max_connections_ = max_connections;
  guard.budget_bytes_ = budget_bytes;
  guard.curve_ = curve;
  return guard;
}

void ConnectionGuard::drain(TimeMs now) {
  if (!monitor_) return;
  for (;;) {
    zmq::message_t event, address;
    if (!monitor_.recv(event, zmq::recv_flags::dontwait)) return;
    if (!event.more() || !monitor_.recv(address, zmq::recv_flags::dontwait)) continue;
    if (event.size() < 6) continue;
    std::uint16_t kind = 0;
    std::int32_t fd = -1;
    std::memcpy(&kind, event.data(), sizeof kind);
    std::memcpy(&fd, static_cast<const char*>(event.data()) + 2, sizeof fd);
    if (kind == ZMQ_EVENT_ACCEPTED) {
      Accepted a;
      a.at = now;
      a.peer_len = sizeof a.peer;
      if (getpeername(fd, reinterpret_cast<sockaddr*>(&a.peer), &a.peer_len) != 0) a.peer_len = 0;
      a.sequence = ++accepted_;
      // Its frames may have come before its event: then what was delivered stays counted.
      auto it = open_.find(fd);
      if (it != open_.end() && it->second.peer_len == a.peer_len && a.peer_len > 0 &&
          std::memcmp(&it->second.peer, &a.peer, a.peer_len) == 0) {
        it->second.at = now;
        continue;
      }
      open_[fd] = a;
    } else {
      open_.erase(fd);
    }
  }
}

std::size_t ConnectionGuard::shed_if_crowded(TimeMs now) {
  if (!monitor_ || limit_ == 0 || open_.size() < capacity()) return 0;
  std::vector<std::pair<TimeMs, int>> oldest;
  for (const auto& [fd, a] : open_)
    if (!a.spoke && now - a.at >= kSilentGraceMs) oldest.emplace_back(a.at, fd);
  std::sort(oldest.begin(), oldest.end());
  // Down to a tenth of the way below the mark, so that it does not run on every connect.
  const std::size_t target =
      capacity() - std::min<std::size_t>(capacity(), std::max<std::size_t>(capacity() / 10, 1));
  std::size_t closed = 0;
  for (const auto& [at, fd] : oldest) {
    if (open_.size() <= target) break;
    Accepted& a = open_[fd];
    switch (standing_of(fd, a.peer, a.peer_len)) {
      case Standing::Silent:
        // libzmq sees the end of the stream and closes its side, which frees the descriptor.
        abort_connection(fd);
        ++closed;
        open_.erase(fd);
        break;
      case Standing::Spoke:
        a.spoke = true;  // a peer that speaks ZeroMQ: never closed here
        break;
      case Standing::Gone:
        open_.erase(fd);  // closed already, its number taken by another
        break;
    }
  }
  closed_silent_ += closed;
  return closed;
}

std::size_t ConnectionGuard::shed_beyond_ceiling(TimeMs now) {
  if (!monitor_ || open_.size() <= ceiling()) return 0;
  // First those that have sent no message at all for the grace (a handshake and nothing:
  // a worker sends Ready and a status client its request at once), oldest first; then the
  // newest.
  std::vector<std::tuple<int, std::uint64_t, int>> order;  // (rank, key, descriptor)
  order.reserve(open_.size());
  for (const auto& [fd, a] : open_) {
    if (a.delivered == 0 && now - a.at >= kSilentGraceMs)
      order.emplace_back(0, a.sequence, fd);
    else
      order.emplace_back(1, std::numeric_limits<std::uint64_t>::max() - a.sequence, fd);
  }
  std::sort(order.begin(), order.end());
  std::size_t closed = 0;
  for (const auto& [rank, key, fd] : order) {
    if (open_.size() <= ceiling()) break;
    if (close_if_ours(fd)) ++closed;
  }
  closed_beyond_ceiling_ += closed;
  return closed;
}

bool ConnectionGuard::close_if_ours(int fd) {
  const auto it = open_.find(fd);
  if (it == open_.end()) return false;
  const bool ours = standing_of(fd, it->second.peer, it->second.peer_len) != Standing::Gone;
  if (ours) abort_connection(fd);
  open_.erase(it);
  return ours;
}

void ConnectionGuard::delivered(int fd, const std::vector<zmq::message_t>& frames) {
  if (fd < 0) return;
  auto it = open_.find(fd);
  // Not seen accepted yet (its event still on the way): counted from its first frame.
  if (it == open_.end()) {
    Accepted a;
    a.peer_len = sizeof a.peer;
    if (getpeername(fd, reinterpret_cast<sockaddr*>(&a.peer), &a.peer_len) != 0) a.peer_len = 0;
    a.spoke = true;
    a.sequence = ++accepted_;
    it = open_.emplace(fd, a).first;
  }
  std::uint64_t bytes = 0;
  // frames[0] is the routing id the ROUTER adds; the rest came over the wire.
  for (std::size_t i = 1; i < frames.size(); ++i) {
    const std::uint64_t body =
        frames[i].size() + (curve_ ? 33 : 0);  // CURVE: "\x07MESSAGE", nonce, MAC, flags
    bytes += zmtp_frame_bytes(body);
  }
  it->second.delivered += bytes;
}

std::size_t ConnectionGuard::shed_hoarders(TimeMs now) {
  if (!monitor_ || now < next_hoard_check_) return 0;
  next_hoard_check_ = now + kHoardCheckMs;
  std::vector<std::pair<std::uint64_t, int>> holding;  // bytes held, descriptor
  holding.reserve(open_.size());
  std::uint64_t total = 0;
  std::size_t closed = 0;
  std::vector<int> over;  // holding more than one connection may
  for (const auto& [fd, a] : open_) {
    const auto read = bytes_read_by_libzmq(fd);
    if (!read) continue;  // closed (its event comes), or not TCP
    const std::uint64_t held = *read > a.delivered ? *read - a.delivered : 0;
    if (held > max_held_per_connection()) {
      over.push_back(fd);
    } else {
      total += held;
      holding.emplace_back(held, fd);
    }
  }
  for (const int fd : over)
    if (close_if_ours(fd)) ++closed;
  if (total > budget_bytes_ && budget_bytes_ > 0) {
    std::sort(holding.begin(), holding.end(), std::greater<>());
    for (const auto& [held, fd] : holding) {
      if (total <= budget_bytes_) break;
      if (close_if_ours(fd)) ++closed;
      total -= held;
    }
  }
  held_bytes_ = total;
  closed_hoarding_ += closed;
  return closed;
}

}  // namespace vivfarm::coordinator
