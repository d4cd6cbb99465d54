// Connections that never send a byte, opened by the hundred against a coordinator with few
// file descriptors: before, they filled its descriptors and locked new workers and status
// clients out for libzmq's 30 s handshake time, with nothing logged. Now a silent connection
// is closed after the peer timeout, or at once when the coordinator comes within its
// reserve of the limit, which it raises where it may and logs (docs/protocol.md, "Frames").
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/resource.h>
#include <sys/socket.h>

#include <nlohmann/json.hpp>

#include "tests/farm/farm_processes.hpp"
#include "tests/farm/farm_study.hpp"
#include "tests/farm/loopback_tcp.hpp"

namespace vivfarm::farm_test {
namespace {

constexpr auto kStudyBound = std::chrono::seconds(180);

// `count` TCP connections to 127.0.0.1:port that send nothing, held until destroyed.
class SilentConnections {
 public:
  SilentConnections(int port, int count) {
    for (int i = 0; i < count; ++i) {
      if (const int fd = connect_loopback(port); fd >= 0) fds_.push_back(fd);
    }
  }
  ~SilentConnections() {
    for (int fd : fds_) close(fd);
  }
  std::size_t size() const { return fds_.size(); }

 private:
  std::vector<int> fds_;
};

TEST(IdleConnections, HundredsThatSendNothingLockNoWorkerOrStatusClientOut) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 2);
  ChildProcess coordinator;
  // 200 descriptors, the soft limit equal to the hard one: the coordinator cannot raise it.
  constexpr rlim_t kLimit = 200;
  coordinator.with_limit(RLIMIT_NOFILE, kLimit, kLimit);
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log");
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  EXPECT_NE(coordinator.log_text().find("200 file descriptors"), std::string::npos) << coordinator.log_text();

  // Twice the coordinator's descriptors, as fast as the test can open them.
  const SilentConnections silent(tcp_port(endpoint), 2 * static_cast<int>(kLimit));
  ASSERT_EQ(silent.size(), 2 * kLimit);
  // A status client gets its answer well inside libzmq's 30 s handshake time; within 10 s
  // here (the coordinator closes what it must within a scan of its loop, 100 ms).
  const fs::path status_out = dir.path() / "status.json";
  ASSERT_EQ(run_vivfarm({"status", "--connect", endpoint, "--json", "--timeout", "10"}, status_out,
                        std::chrono::seconds(30)),
            0)
      << file_text(status_out) << coordinator.log_text();
  const nlohmann::json status = nlohmann::json::parse(file_text(status_out), nullptr, false);
  ASSERT_TRUE(status.is_object()) << file_text(status_out);
  EXPECT_GT(status["rejected_frames"]["silent_connections"].get<int>(), 0);
  // And a worker runs the whole study while the silent connections are still held open.
  ChildProcess worker({"worker", "--connect", endpoint, "--until-done"}, dir.path() / "worker.log");
  const auto code = coordinator.wait_for(kStudyBound);
  ASSERT_TRUE(code.has_value()) << coordinator.log_text() << worker.log_text();
  EXPECT_EQ(*code, 0);
  EXPECT_EQ(read_study(db).results.size(), 3u);
  EXPECT_NE(coordinator.log_text().find("that had sent nothing"), std::string::npos);
}

TEST(IdleConnections, TheCoordinatorRaisesItsDescriptorLimitToTheHardOneAndSaysSo) {
  TempDir dir;
  const fs::path db = stored_study(dir.path(), 1);
  ChildProcess coordinator;
  coordinator.with_limit(RLIMIT_NOFILE, 100, 400);
  const std::string endpoint =
      start_coordinator(coordinator, db, "tcp://127.0.0.1:*", dir.path() / "coordinator.log", false);
  ASSERT_FALSE(endpoint.empty()) << coordinator.log_text();
  EXPECT_NE(coordinator.log_text().find("400 file descriptors (raised from 100)"), std::string::npos)
      << coordinator.log_text();
  // Below 1,024 it warns: a cluster's workers would not all fit.
  EXPECT_NE(coordinator.log_text().find("[warning]"), std::string::npos) << coordinator.log_text();
  coordinator.signal(SIGTERM);
  EXPECT_EQ(coordinator.wait_for(std::chrono::seconds(30)), std::optional<int>(0));
}

}  // namespace
}  // namespace vivfarm::farm_test
