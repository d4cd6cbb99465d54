#include "coordinator/internal/connection_guard.hpp"

#include <linux/tcp.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <vector>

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

}  // namespace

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
                                                 std::uint64_t limit, std::uint64_t reserve) {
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
        shutdown(fd, SHUT_RDWR);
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

}  // namespace vivfarm::coordinator
