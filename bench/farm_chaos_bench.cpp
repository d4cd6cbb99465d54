// A standing fault test of the farm: a study of a few hundred short cases served by a real
// coordinator and real workers (the built `vivfarm`, on 127.0.0.1) while, at seeded random
// moments, workers and the coordinator are killed (kill -9) and restarted, and stopped
// (SIGSTOP) past the peer timeout and continued; malformed frames and silent TCP
// connections are sent alongside all the while. The same study is run once without faults.
//
//   build/bench/farm_chaos_bench [--designs 300] [--kills 60] [--workers 2] [--seed 1]
//                                [--t-end 0.5] [--vivfarm build/bin/vivfarm]
//
// Prints the faults made, and what they cost: cases lost (neither done nor failed at the
// end), duplicated (a result recorded twice or beside a case not done), failed for no fault
// of their design (done in the run without faults), results that differ from that run's,
// and whether the front is exact (the same cases, the same objectives, as the run without
// faults). Exits 0 when all of those are 0 and the front is exact, 1 otherwise; the short
// form (--designs 30 --kills 8 --t-end 1) is registered with ctest.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <zmq.hpp>

#include <fcntl.h>
#include <algorithm>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/farm_study_spec.hpp"
#include "results/study_front.hpp"
#include "storage/study_db.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

// A child `vivfarm` process, its output appended to a log; killed with the bench.
class Child {
 public:
  Child() = default;
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { kill9(); }

  void start(const std::string& bin, const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> text{bin};
    text.insert(text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& a : text) argv.push_back(a.data());
    argv.push_back(nullptr);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    pid_ = fork();
    if (pid_ == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (fd >= 0) {
        dup2(fd, STDOUT_FILENO);
        dup2(fd, STDERR_FILENO);
      }
      execv(argv[0], argv.data());
      _exit(127);
    }
    if (fd >= 0) close(fd);
    stopped_ = false;
  }
  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) pid_ = -1;
    return pid_ > 0;
  }
  void signal(int sig) {
    if (pid_ > 0) ::kill(pid_, sig);
    if (sig == SIGSTOP) stopped_ = true;
    if (sig == SIGCONT) stopped_ = false;
  }
  void kill9() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
    stopped_ = false;
  }
  // SIGTERM, then kill -9 after `bound`; the exit code (128 + signal), or -1.
  int stop(std::chrono::milliseconds bound) {
    if (pid_ <= 0) return -1;
    ::kill(pid_, SIGCONT);
    ::kill(pid_, SIGTERM);
    const auto until = Clock::now() + bound;
    int status = 0;
    while (Clock::now() < until) {
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      }
      std::this_thread::sleep_for(20ms);
    }
    kill9();
    return -1;
  }
  bool stopped() const { return stopped_; }

 private:
  pid_t pid_ = -1;
  bool stopped_ = false;
};

// `vivfarm ARGS` to its end; its exit code.
int run_vivfarm(const std::string& bin, const std::vector<std::string>& args, const fs::path& log) {
  std::string command = "'" + bin + "'";
  for (const std::string& a : args) command += " '" + a + "'";
  command += " >> '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A port on 127.0.0.1 that was free a moment ago, or -1 if none could be had.
int free_port() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof addr;
  const bool bound = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                     getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
  close(fd);
  return bound ? ntohs(addr.sin_port) : -1;
}

// A plain TCP connection to 127.0.0.1:port (-1 if refused), optionally sending `bytes`.
int tcp_connect(int port, const std::string& bytes = {}) {
  const int fd = socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    close(fd);
    return -1;
  }
  if (!bytes.empty()) (void)!send(fd, bytes.data(), bytes.size(), MSG_NOSIGNAL);
  return fd;
}

// Sent alongside the faults until `stop`: garbage ZeroMQ frames from a DEALER, raw bytes that
// are not ZeroMQ, and connections that say nothing, held a while.
struct Noise {
  std::atomic<std::int64_t> frames{0}, raw{0}, silent{0};
  void run(int port, std::uint64_t seed, const std::atomic<bool>& stop) {
    std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
    zmq::context_t context(1);
    zmq::socket_t dealer(context, zmq::socket_type::dealer);
    dealer.set(zmq::sockopt::linger, 0);
    dealer.set(zmq::sockopt::sndhwm, 100);
    dealer.connect("tcp://127.0.0.1:" + std::to_string(port));
    std::vector<std::pair<int, Clock::time_point>> held;
    while (!stop.load()) {
      std::string garbage(1 + rng() % 64, '\0');
      for (char& c : garbage) c = static_cast<char>(rng());
      if (dealer.send(zmq::buffer(garbage), zmq::send_flags::dontwait)) ++frames;
      zmq::message_t reply;
      while (dealer.recv(reply, zmq::recv_flags::dontwait)) {
      }
      if (rng() % 4 == 0) {
        if (int fd = tcp_connect(port, "GET / HTTP/1.0\r\n\r\n" + garbage); fd >= 0) {
          ++raw;
          close(fd);
        }
      }
      if (held.size() < 20) {
        if (int fd = tcp_connect(port); fd >= 0) {
          ++silent;
          held.emplace_back(fd, Clock::now() + std::chrono::milliseconds(500 + rng() % 3000));
        }
      }
      for (auto it = held.begin(); it != held.end();) {
        if (Clock::now() >= it->second) {
          close(it->first);
          it = held.erase(it);
        } else {
          ++it;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20 + rng() % 40));
    }
    for (auto& [fd, until] : held) close(fd);
  }
};

std::optional<vivfarm::storage::StudySnapshot> snapshot_of(const fs::path& db) {
  auto reader = vivfarm::storage::StudyDb::open_read_only(db.string());
  if (!reader) return std::nullopt;
  auto snapshot = reader->load_snapshot();
  if (!snapshot) return std::nullopt;
  return std::move(*snapshot);
}

std::optional<vivfarm::storage::StateCounts> counts_of(const fs::path& db) {
  auto reader = vivfarm::storage::StudyDb::open_read_only(db.string());
  if (!reader) return std::nullopt;
  auto counts = reader->state_counts();
  if (!counts) return std::nullopt;
  return *counts;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

bool same_metrics(const vivfarm::storage::CaseResult& a, const vivfarm::storage::CaseResult& b) {
  if (!same_bits(a.metrics.e_viv, b.metrics.e_viv) || !same_bits(a.metrics.e_drag, b.metrics.e_drag))
    return false;
  if (a.metrics.p2p.size() != b.metrics.p2p.size()) return false;
  for (std::size_t k = 0; k < a.metrics.p2p.size(); ++k)
    if (!same_bits(a.metrics.p2p[k], b.metrics.p2p[k])) return false;
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Kills, stops and garbage against a running study; prints what they cost"};
  int designs = 300, kills_wanted = 60, workers = 2;
  std::uint64_t seed = 1;
  double t_end = 0.5;
  int time_limit_s = 900;
  std::string bin = fs::path(VIVFARM_BINARY_DIR) / "bin/vivfarm";
  app.add_option("--designs", designs, "designs in the study (and the baseline)");
  app.add_option("--kills", kills_wanted, "kill -9s to make while the study runs (workers and coordinator)");
  app.add_option("--workers", workers, "worker processes (one job each)");
  app.add_option("--seed", seed, "seed of the study and of the faults' moments");
  app.add_option("--t-end", t_end, "simulated seconds per case");
  app.add_option("--time-limit", time_limit_s, "seconds before the bench gives up on the study ending");
  app.add_option("--vivfarm", bin, "the vivfarm program");
  CLI11_PARSE(app, argc, argv);
  signal(SIGPIPE, SIG_IGN);

  std::string pattern = (fs::temp_directory_path() / "vivfarm-chaos-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) return 1;
  const fs::path dir = pattern;
  const fs::path spec = dir / "study.toml";
  std::ofstream(spec) << vivfarm::bench::farm_study_spec("farm-chaos", designs, t_end, seed);
  const fs::path clean_db = dir / "clean.db", chaos_db = dir / "chaos.db";
  const fs::path log = dir / "bench.log";

  // The run without faults: the reference.
  const auto clean_start = Clock::now();
  if (run_vivfarm(bin,
                  {"run", spec.string(), "--db", clean_db.string(), "--workers", std::to_string(workers)},
                  log) != 0) {
    std::fprintf(stderr, "the run without faults failed; see %s\n", log.c_str());
    return 1;
  }
  const double clean_s = std::chrono::duration<double>(Clock::now() - clean_start).count();
  if (run_vivfarm(bin, {"study", "create", spec.string(), "--db", chaos_db.string()}, log) != 0) return 1;

  const int port = free_port();
  if (port < 0) {
    std::fprintf(stderr, "no free port on 127.0.0.1 for the coordinator\n");
    return 1;
  }
  const std::string endpoint = "tcp://127.0.0.1:" + std::to_string(port);
  const auto start_coordinator = [&](Child& c) {
    c.start(bin, {"coordinator", "--db", chaos_db.string(), "--bind", endpoint}, dir / "coordinator.log");
  };
  const auto start_worker = [&](Child& w, int k) {
    w.start(bin, {"worker", "--connect", endpoint, "--jobs", "1", "--name", "w" + std::to_string(k)},
            dir / ("worker" + std::to_string(k) + ".log"));
  };
  Child coordinator;
  std::vector<Child> crew(static_cast<std::size_t>(workers));
  start_coordinator(coordinator);
  for (int k = 0; k < workers; ++k) start_worker(crew[static_cast<std::size_t>(k)], k);

  std::atomic<bool> quiet{false};
  Noise noise;
  std::thread noise_thread([&] { noise.run(port, seed, quiet); });

  // The faults, at seeded moments: kill -9 (and restart after a moment) or SIGSTOP past the
  // peer timeout (2 s) and SIGCONT, of a worker or the coordinator.
  std::mt19937_64 rng(seed);
  int worker_kills = 0, coordinator_kills = 0, worker_stops = 0, coordinator_stops = 0;
  struct Pending {
    Clock::time_point at;
    int who;       // -1 the coordinator, else a worker
    bool restart;  // else SIGCONT
  };
  std::vector<Pending> pending;
  const auto chaos_start = Clock::now();
  const auto deadline = chaos_start + std::chrono::seconds(time_limit_s);
  auto next_fault = Clock::now() + std::chrono::milliseconds(200 + rng() % 600);
  bool complete = false;
  int restarts_of_coordinator = 0;
  while (Clock::now() < deadline) {
    const auto now = Clock::now();
    for (auto it = pending.begin(); it != pending.end();) {
      if (now < it->at) {
        ++it;
        continue;
      }
      Child& c = it->who < 0 ? coordinator : crew[static_cast<std::size_t>(it->who)];
      if (it->restart) {
        if (it->who < 0) {
          start_coordinator(c);
          ++restarts_of_coordinator;
        } else {
          start_worker(c, it->who);
        }
      } else {
        c.signal(SIGCONT);
      }
      it = pending.erase(it);
    }
    const int kills = worker_kills + coordinator_kills;
    if (auto counts = counts_of(chaos_db); counts && counts->pending + counts->leased == 0) {
      complete = true;
      if (pending.empty()) break;
    }
    const int who = static_cast<int>(rng() % static_cast<std::uint64_t>(workers + 1)) - 1;
    const bool busy =
        std::any_of(pending.begin(), pending.end(), [&](const Pending& p) { return p.who == who; });
    if (kills < kills_wanted && now >= next_fault && !busy) {
      Child& c = who < 0 ? coordinator : crew[static_cast<std::size_t>(who)];
      if (rng() % 4 != 0) {
        c.kill9();
        (who < 0 ? coordinator_kills : worker_kills) += 1;
        pending.push_back({now + std::chrono::milliseconds(rng() % 800), who, true});
      } else {
        c.signal(SIGSTOP);
        (who < 0 ? coordinator_stops : worker_stops) += 1;
        pending.push_back({now + std::chrono::milliseconds(2500 + rng() % 1500), who, false});
      }
      next_fault = now + std::chrono::milliseconds(100 + rng() % 500);
    }
    std::this_thread::sleep_for(50ms);
  }
  const double chaos_s = std::chrono::duration<double>(Clock::now() - chaos_start).count();
  quiet = true;
  noise_thread.join();
  for (Child& w : crew) w.stop(10s);
  const int coordinator_exit = coordinator.stop(30s);

  const auto clean = snapshot_of(clean_db);
  const auto chaos = snapshot_of(chaos_db);
  if (!clean || !chaos) {
    std::fprintf(stderr, "cannot read the studies in %s\n", dir.c_str());
    return 1;
  }
  std::map<std::int64_t, const vivfarm::storage::CaseResult*> clean_result, chaos_result;
  for (const auto& r : clean->results) clean_result[r.case_id] = &r;
  std::int64_t duplicated = 0;
  for (const auto& r : chaos->results)
    if (!chaos_result.emplace(r.case_id, &r).second) ++duplicated;
  std::map<std::int64_t, vivfarm::storage::CaseState> clean_state;
  for (const auto& c : clean->cases) clean_state[c.definition.id] = c.state;
  std::int64_t lost = 0, failed_no_fault = 0, differ = 0, done = 0;
  for (const auto& c : chaos->cases) {
    const std::int64_t id = c.definition.id;
    const bool has_result = chaos_result.count(id) == 1;
    if (c.state == vivfarm::storage::CaseState::done) {
      ++done;
      if (!has_result) ++lost;
      auto reference = clean_result.find(id);
      if (has_result &&
          (reference == clean_result.end() || !same_metrics(*chaos_result[id], *reference->second)))
        ++differ;
    } else if (c.state == vivfarm::storage::CaseState::failed) {
      if (has_result) ++duplicated;
      if (clean_state[id] == vivfarm::storage::CaseState::done) {
        ++failed_no_fault;
        std::printf("  case %lld failed (%s: %s) but is done without faults\n", static_cast<long long>(id),
                    c.failure_kind.c_str(), c.failure_message.c_str());
      }
    } else {
      ++lost;
    }
  }
  const std::size_t objectives = chaos->definition.objective_names.size();
  const auto front_clean = vivfarm::results::rebuild_front(clean->cases, clean->results, objectives);
  const auto front_chaos = vivfarm::results::rebuild_front(chaos->cases, chaos->results, objectives);
  bool front_exact = front_clean.archive.case_ids() == front_chaos.archive.case_ids() &&
                     front_clean.selected == front_chaos.selected;
  for (std::int64_t id : front_clean.archive.case_ids())
    if (front_exact && front_clean.archive.objectives_of(id) != front_chaos.archive.objectives_of(id))
      front_exact = false;

  const int kills = worker_kills + coordinator_kills;
  std::printf("farm chaos: %zu cases (%d designs, t_end %g s), %d workers, seed %llu\n", chaos->cases.size(),
              designs, t_end, workers, static_cast<unsigned long long>(seed));
  std::printf("  without faults: %.1f s; with them: %.1f s (%s)\n", clean_s, chaos_s,
              complete ? "complete" : "NOT complete within the time limit");
  std::printf("  kills (kill -9): %d (%d of workers, %d of the coordinator, restarted %d times)\n", kills,
              worker_kills, coordinator_kills, restarts_of_coordinator);
  std::printf(
      "  stops past the peer timeout (SIGSTOP 2.5-4 s, SIGCONT): %d of workers, %d of the coordinator\n",
      worker_stops, coordinator_stops);
  std::printf(
      "  sent alongside: %lld garbage frames, %lld raw non-ZeroMQ connections, %lld silent connections\n",
      static_cast<long long>(noise.frames.load()), static_cast<long long>(noise.raw.load()),
      static_cast<long long>(noise.silent.load()));
  std::printf("  cases done %lld; lost %lld; duplicated %lld; failed for no fault of their design %lld\n",
              static_cast<long long>(done), static_cast<long long>(lost), static_cast<long long>(duplicated),
              static_cast<long long>(failed_no_fault));
  std::printf("  results that differ from the run without faults: %lld\n", static_cast<long long>(differ));
  std::printf("  front: %zu designs, %s as without faults (members, objectives and the selected design)\n",
              front_chaos.archive.size(), front_exact ? "exact: the same" : "NOT the same");
  std::printf("  coordinator's last exit: %d; logs in %s\n", coordinator_exit, dir.c_str());
  const bool held = complete && lost == 0 && duplicated == 0 && failed_no_fault == 0 && differ == 0 &&
                    front_exact && kills >= kills_wanted;
  if (kills < kills_wanted)
    std::printf("  only %d of the %d kills were made before the study ended\n", kills, kills_wanted);
  std::printf("%s\n", held ? "held" : "DID NOT HOLD");
  if (held && std::getenv("VIVFARM_KEEP_TEST_DIRS") == nullptr) {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  return held ? 0 : 1;
}
