// The coordinator's memory on a large study: creates a study of N designs with `vivfarm study
// create`, starts `vivfarm coordinator` on it, and prints the coordinator's resident memory
// (VmRSS) and its peak (VmHWM, /proc/PID/status) once it listens, and again after it has
// served M cases to a worker of this bench that answers each at once (a real outcome's shape,
// objectives drawn from the case id, so that the front grows as it would). Then it stops the
// coordinator, opens the study again (a resume, the front rebuilt from M results) and prints
// the same once more. Prints figures; asserts nothing. The study is made in a temporary
// folder under --dir and removed at the end (10^6 designs take about 700 MB there).
//
//   build/bench/coordinator_memory_bench [--designs 100000] [--serve 20000] [--dir /tmp]
//                                        [--vivfarm build/bin/vivfarm] [--keep]
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <zmq.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/farm_study_spec.hpp"
#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

pid_t spawn(const std::string& bin, const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> text{bin};
  text.insert(text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const pid_t pid = fork();
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    execv(argv[0], argv.data());
    _exit(127);
  }
  if (fd >= 0) close(fd);
  return pid;
}

// VmRSS and VmHWM of a process, in MB (10^6 bytes); -1 when unread.
struct Memory {
  double rss_mb = -1, hwm_mb = -1;
};
Memory memory_of(pid_t pid) {
  Memory m;
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) m.rss_mb = std::stod(line.substr(6)) * 1024 / 1e6;  // kB
    if (line.rfind("VmHWM:", 0) == 0) m.hwm_mb = std::stod(line.substr(6)) * 1024 / 1e6;
  }
  return m;
}

struct Coordinator {
  pid_t pid = -1;
  std::string endpoint;
  double listening_s = 0;  // from its start to the endpoint file
};

Coordinator start_coordinator(const std::string& bin, const fs::path& db, const fs::path& log) {
  const fs::path endpoint_file = db.string() + ".endpoint";
  std::error_code ignored;
  fs::remove(endpoint_file, ignored);
  Coordinator c;
  const auto t0 = Clock::now();
  c.pid = spawn(bin,
                {"coordinator", "--db", db.string(), "--bind", "tcp://127.0.0.1:*", "--endpoint-file",
                 endpoint_file.string()},
                log);
  while (c.endpoint.empty()) {
    int status = 0;
    if (waitpid(c.pid, &status, WNOHANG) == c.pid) {
      std::fprintf(stderr, "coordinator_memory_bench: the coordinator ended (see %s)\n", log.c_str());
      std::exit(1);
    }
    std::ifstream in(endpoint_file);
    std::getline(in, c.endpoint);
    if (c.endpoint.empty()) std::this_thread::sleep_for(20ms);
  }
  c.listening_s = std::chrono::duration<double>(Clock::now() - t0).count();
  return c;
}

void stop(const Coordinator& c) {
  ::kill(c.pid, SIGTERM);
  waitpid(c.pid, nullptr, 0);
}

// One worker connection that answers every case at once until `cases` are acknowledged;
// returns the results per second it saw acknowledged.
double serve(const std::string& endpoint, long cases) {
  zmq::context_t context(1);
  zmq::socket_t socket(context, zmq::socket_type::dealer);
  socket.set(zmq::sockopt::linger, 0);
  socket.connect(endpoint);
  auto send = [&](vivfarm::wire::Envelope e) {
    socket.send(zmq::buffer(vivfarm::proto::encode_frame(e)), zmq::send_flags::none);
  };
  vivfarm::wire::Envelope ready = vivfarm::proto::make_envelope();
  ready.mutable_ready()->set_worker_name("memory-bench");
  ready.mutable_ready()->set_jobs(1);
  ready.mutable_ready()->set_credit(64);
  send(ready);
  long acked = 0;
  bool complete = false;
  const auto t0 = Clock::now();
  auto last_beat = t0;
  while (acked < cases && !complete) {
    if (Clock::now() - last_beat > 300ms) {
      vivfarm::wire::Envelope beat = vivfarm::proto::make_envelope();
      beat.mutable_heartbeat();
      send(beat);
      last_beat = Clock::now();
    }
    zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
    zmq::poll(&item, 1, 100ms);
    zmq::message_t frame;
    while (socket.recv(frame, zmq::recv_flags::dontwait)) {
      const auto decoded = vivfarm::proto::decode_frame(
          std::string_view(static_cast<const char*>(frame.data()), frame.size()));
      if (!decoded.ok()) continue;
      const vivfarm::wire::Envelope& e = decoded.envelope;
      if (e.has_ack()) ++acked;
      if (e.has_study_complete()) complete = true;
      if (!e.has_assignment()) continue;
      const auto& a = e.assignment();
      std::mt19937_64 rng(static_cast<std::uint64_t>(a.case_id()) * 0x9E3779B97F4A7C15ull);
      std::uniform_real_distribution<double> u(0.5, 1.5);
      vivfarm::wire::Envelope reply = vivfarm::proto::make_envelope();
      vivfarm::wire::CaseOutcome* o = reply.mutable_outcome();
      o->set_study_key(a.study_key());
      o->set_case_id(a.case_id());
      o->set_attempt(a.attempt());
      o->set_kind(vivfarm::wire::OUTCOME_OK);
      o->mutable_metrics()->set_e_viv(u(rng));
      o->mutable_metrics()->set_e_drag(u(rng));
      for (int k = 0; k < 3; ++k) o->mutable_metrics()->add_p2p(0.1 * u(rng));
      o->mutable_stats()->set_steps(100);
      o->mutable_stats()->set_dt(1e-4);
      o->mutable_stats()->set_scheme("rk4");
      o->set_wall_s(0.01);
      o->set_worker_name("memory-bench");
      o->set_credit(1);
      send(reply);
    }
  }
  return static_cast<double>(acked) / std::chrono::duration<double>(Clock::now() - t0).count();
}

void print_memory(const char* when, const Memory& m) {
  std::printf("  %-46s VmRSS %8.1f MB   VmHWM %8.1f MB\n", when, m.rss_mb, m.hwm_mb);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The coordinator's memory on a study of N designs, listening and serving"};
  long designs = 100000, served = 20000;
  std::string dir_root = "/tmp";
  std::string bin = fs::path(VIVFARM_BINARY_DIR) / "bin/vivfarm";
  bool keep = false;
  app.add_option("--designs", designs, "designs in the study (and the baseline)")->capture_default_str();
  app.add_option("--serve", served, "cases served to the bench's worker")->capture_default_str();
  app.add_option("--dir", dir_root, "where the study's temporary folder is made")->capture_default_str();
  app.add_option("--vivfarm", bin, "the vivfarm program");
  app.add_flag("--keep", keep, "keep the study folder");
  CLI11_PARSE(app, argc, argv);
  signal(SIGPIPE, SIG_IGN);

  std::string pattern = (fs::path(dir_root) / "vivfarm-memory-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) return 1;
  const fs::path dir = pattern;
  const fs::path spec = dir / "study.toml", db = dir / "study.db", log = dir / "log.txt";
  std::ofstream(spec) << vivfarm::bench::farm_study_spec("memory", designs, 0.01, 5);

  const auto t0 = Clock::now();
  const pid_t create = spawn(bin, {"study", "create", spec.string(), "--db", db.string()}, log);
  int status = 0;
  rusage usage{};
  wait4(create, &status, 0, &usage);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "coordinator_memory_bench: study create failed (see %s)\n", log.c_str());
    return 1;
  }
  const double create_s = std::chrono::duration<double>(Clock::now() - t0).count();
  std::error_code ec;
  const double db_mb = static_cast<double>(fs::file_size(db, ec)) / 1e6;
  std::printf("study of %ld designs: %.0f MB database; study create %.1f s, peak %.0f MB\n", designs, db_mb,
              create_s, static_cast<double>(usage.ru_maxrss) * 1024 / 1e6);

  Coordinator c = start_coordinator(bin, db, log);
  std::printf("coordinator listening after %.2f s\n", c.listening_s);
  print_memory("listening", memory_of(c.pid));
  const double rate = serve(c.endpoint, served);
  print_memory(("after serving " + std::to_string(served) + " cases").c_str(), memory_of(c.pid));
  std::printf("  (%.0f results/s to one connection of 64 cases in flight)\n", rate);
  stop(c);

  Coordinator again = start_coordinator(bin, db, log);
  std::printf("reopened (front rebuilt from %ld results) after %.2f s\n", served, again.listening_s);
  print_memory("listening", memory_of(again.pid));
  stop(again);

  if (!keep)
    fs::remove_all(dir, ec);
  else
    std::printf("kept %s\n", dir.c_str());
  return 0;
}
