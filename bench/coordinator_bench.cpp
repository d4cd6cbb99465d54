// Coordinator throughput: sustained results per second with 50 and 200
// concurrent worker connections, and the coordinator's cost per case.
// Prints figures; asserts nothing.
//
// The coordinator runs as it does in production (a real study database in a
// temporary folder, real ZeroMQ over 127.0.0.1) in a child process, so its
// CPU time (loop, ZeroMQ I/O thread, SQLite commits) is measured apart from
// the worker side. The worker connections are DEALER sockets driven by two
// threads of this process, speaking the real protocol. Two modes:
//   answer    each case is answered at once with the outcome of a real run
//             (the baseline, simulated once at start): the coordinator is the limit;
//   simulate  each case is really simulated (the study's deck with its
//             overrides, t_end of a few ms) before it is answered.
//
// With --curve every connection is CurveZMQ, as a farm with keys runs (docs/protocol.md,
// "Keys"): the coordinator's ZAP handler admits each connection's key, and every frame is
// encrypted both ways; --curve both runs each row in clear and then with CURVE.
//
//   build/bench/coordinator_bench [--cases N] [--simulate-cases M] [--t-end S]
//                                 [--connections 50,200] [--credit K] [--curve off|on|both]
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <unordered_map>
#include <vector>

#include <zmq.hpp>

#include "coordinator/coordinator.hpp"
#include "proto/content_hash.hpp"
#include "proto/curve_keys.hpp"
#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "results/study_front.hpp"
#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "storage/study_db.hpp"
#include "study/settings_codec.hpp"
#include "study/study_builder.hpp"
#include "worker/case_runner.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using vivfarm::wire::Envelope;

constexpr int kDriverThreads = 2;
constexpr auto kRunBound = std::chrono::seconds(600);

struct Study {
  vivfarm::study::StudyDefinition definition;
  std::vector<vivfarm::study::CaseDef> cases;
};

Study make_study(const fs::path& dir, int designs, double t_end) {
  const fs::path deck = fs::path(VIVFARM_SOURCE_DIR) / "examples/decks/p1/cable_bnes3.dat";
  std::string spec = "name = \"bench\"\nseed = 3\ndeck = \"" + deck.string() +
                     "\"\nmass_matching = true\n[simulation]\nt_end = " + std::to_string(t_end) +
                     "\nscheme = \"auto\"\n[metrics]\nwindow = [0.0, " + std::to_string(t_end) +
                     "]\n[sampling]\nn_designs = " + std::to_string(designs) + "\n";
  for (int k = 1; k <= 3; ++k) {
    spec += "[[variable]]\nname = \"M" + std::to_string(k) + "\"\ntarget = \"point." + std::to_string(k + 2) +
            ".mass\"\nmin = 3.0\nmax = 5.0\n";
    spec += "[[variable]]\nname = \"EA" + std::to_string(k) + "\"\ntarget = \"line_type.bungee" +
            std::to_string(k) + ".EA\"\nmin = 1e6\nmax = 1e8\nscale = \"log10\"\n";
  }
  const fs::path spec_file = dir / "bench.toml";
  std::ofstream(spec_file) << spec;
  auto built = vivfarm::study::create_study(spec_file);
  if (!built) {
    std::fprintf(stderr, "coordinator_bench: %s\n", built.error().message.c_str());
    std::exit(1);
  }
  return {built->definition, built->cases};
}

// What a connection needs to really run a case.
struct SolverInputs {
  std::shared_ptr<const vivfarm::deck::Deck> design, baseline;
  std::shared_ptr<const vivfarm::current::CurrentField> current;
  vivfarm::worker::CaseRunner runner = vivfarm::worker::solver_case_runner();
};

SolverInputs parse_inputs(const vivfarm::study::StudyDefinition& d) {
  SolverInputs in;
  auto design = vivfarm::deck::read_deck_text(d.deck_text, "bench deck");
  auto baseline = vivfarm::deck::read_deck_text(d.baseline_deck_text, "bench baseline");
  auto current = vivfarm::current::read_current_text(d.current_text, d.current_kind, "bench current");
  if (!design || !baseline || !current) {
    std::fprintf(stderr, "coordinator_bench: cannot parse the study texts\n");
    std::exit(1);
  }
  in.design = std::make_shared<const vivfarm::deck::Deck>(std::move(*design));
  in.baseline = std::make_shared<const vivfarm::deck::Deck>(std::move(*baseline));
  in.current = std::make_shared<const vivfarm::current::CurrentField>(std::move(*current));
  return in;
}

vivfarm::worker::CaseInput input_of(const vivfarm::wire::CaseAssignment& a, const SolverInputs& s,
                                    const std::string& baseline_hash) {
  vivfarm::worker::CaseInput in;
  in.case_id = a.case_id();
  in.deck = a.deck_hash() == baseline_hash ? s.baseline : s.design;
  in.current = s.current;
  for (const auto& o : a.overrides()) in.overrides.emplace_back(o.path(), o.value());
  auto settings = vivfarm::study::settings_from_json(a.settings_json());
  if (!settings) {
    std::fprintf(stderr, "coordinator_bench: %s\n", settings.error().message.c_str());
    std::exit(1);
  }
  in.settings = vivfarm::study::run_settings(*settings);
  in.context = "bench case " + std::to_string(a.case_id());
  return in;
}

// Answer mode: the one real outcome, its objectives scaled per case by
// factors in [0.5, 1.5) drawn from the case id, so that results differ and
// the Pareto front grows as it would (identical vectors would all stay on it).
void spread(vivfarm::wire::CaseOutcome& outcome, std::int64_t case_id) {
  std::mt19937_64 rng(static_cast<std::uint64_t>(case_id) * 0x9E3779B97F4A7C15ull);
  std::uniform_real_distribution<double> factor(0.5, 1.5);
  vivfarm::wire::Metrics* m = outcome.mutable_metrics();
  m->set_e_viv(m->e_viv() * factor(rng));
  m->set_e_drag(m->e_drag() * factor(rng));
  for (int k = 0; k < m->p2p_size(); ++k) m->set_p2p(k, m->p2p(k) * factor(rng));
}

struct DriverReport {
  std::vector<Clock::time_point> acks;  // when each acknowledgement arrived
  std::vector<double> ack_latency_s;    // outcome sent -> its ack received
  double solver_s = 0;                  // wall time spent in the solver
  std::size_t simulated = 0;
  std::size_t rejoins = 0;
  std::size_t unfinished = 0;  // connections never told the study is complete
};

// Drives `count` connections until each hears the study is complete, or
// until every case is acknowledged (a connection whose Ready arrives after
// the coordinator left is never told).
// The keys of a CURVE run: the coordinator's pair and one pair every connection shares.
struct BenchKeys {
  vivfarm::proto::CurveKeyPair coordinator, client;
  vivfarm::proto::CurveClientKeys client_keys() const { return {coordinator.public_key, client}; }
};

DriverReport drive(const std::string& endpoint, int first, int count, int credit, bool simulate,
                   const SolverInputs* solver, const std::string& baseline_hash,
                   const vivfarm::wire::CaseOutcome& answer, std::atomic<std::size_t>& all_acks,
                   std::size_t cases, const BenchKeys* keys) {
  DriverReport report;
  zmq::context_t context(1);
  std::vector<zmq::socket_t> sockets;
  std::vector<bool> done(static_cast<std::size_t>(count), false);
  std::vector<std::unordered_map<std::int64_t, Clock::time_point>> sent(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    sockets.emplace_back(context, zmq::socket_type::dealer);
    sockets.back().set(zmq::sockopt::linger, 0);
    if (keys != nullptr &&
        !vivfarm::proto::apply_curve_client(sockets.back().handle(), keys->client_keys())) {
      std::fprintf(stderr, "coordinator_bench: cannot set the CURVE keys\n");
      std::exit(1);
    }
    sockets.back().connect(endpoint);
    Envelope ready = vivfarm::proto::make_envelope();
    ready.mutable_ready()->set_worker_name("bench-" + std::to_string(first + i));
    ready.mutable_ready()->set_jobs(1);
    ready.mutable_ready()->set_credit(static_cast<std::uint32_t>(credit));
    sockets.back().send(zmq::buffer(vivfarm::proto::encode_frame(ready)), zmq::send_flags::none);
  }
  std::atomic<bool> cancel{false};
  std::vector<zmq::pollitem_t> items(sockets.size());
  auto last_heartbeat = Clock::now();
  const auto deadline = Clock::now() + kRunBound;
  std::size_t finished = 0;
  // A real worker heartbeats from its own thread; here the thread that
  // simulates also heartbeats, after every case if need be.
  auto heartbeat_if_due = [&] {
    if (Clock::now() - last_heartbeat < vivfarm::proto::kHeartbeatInterval / 2) return;
    Envelope heartbeat = vivfarm::proto::make_envelope();
    heartbeat.mutable_heartbeat();
    const std::string payload = vivfarm::proto::encode_frame(heartbeat);
    for (auto& s : sockets) s.send(zmq::buffer(payload), zmq::send_flags::dontwait);
    last_heartbeat = Clock::now();
  };
  std::optional<Clock::time_point> all_acked;
  while (finished < sockets.size() && Clock::now() < deadline) {
    if (!all_acked && all_acks.load() >= cases) all_acked = Clock::now();
    if (all_acked && Clock::now() - *all_acked > std::chrono::seconds(3)) break;
    for (std::size_t i = 0; i < sockets.size(); ++i) {
      items[i] = {sockets[i].handle(), 0, ZMQ_POLLIN, 0};
    }
    zmq::poll(items.data(), items.size(), std::chrono::milliseconds(100));
    for (std::size_t i = 0; i < sockets.size(); ++i) {
      if ((items[i].revents & ZMQ_POLLIN) == 0) continue;
      zmq::message_t frame;
      while (sockets[i].recv(frame, zmq::recv_flags::dontwait)) {
        const auto decoded = vivfarm::proto::decode_frame(
            std::string_view(static_cast<const char*>(frame.data()), frame.size()));
        if (!decoded.ok()) continue;
        const Envelope& e = decoded.envelope;
        if (e.has_ack()) {
          const auto now = Clock::now();
          report.acks.push_back(now);
          all_acks.fetch_add(1);
          auto it = sent[i].find(e.ack().case_id());
          if (it != sent[i].end()) {
            report.ack_latency_s.push_back(std::chrono::duration<double>(now - it->second).count());
            sent[i].erase(it);
          }
        } else if (e.has_rejoin()) {
          // Dropped as silent (this thread was busy simulating): announce again.
          Envelope again = vivfarm::proto::make_envelope();
          again.mutable_ready()->set_worker_name("bench-" + std::to_string(first + static_cast<int>(i)));
          again.mutable_ready()->set_jobs(1);
          again.mutable_ready()->set_credit(static_cast<std::uint32_t>(credit));
          sockets[i].send(zmq::buffer(vivfarm::proto::encode_frame(again)), zmq::send_flags::dontwait);
          ++report.rejoins;
        } else if (e.has_study_complete()) {
          if (!done[i]) ++finished;
          done[i] = true;
        } else if (e.has_assignment()) {
          const auto& a = e.assignment();
          Envelope reply = vivfarm::proto::make_envelope();
          vivfarm::wire::CaseOutcome* outcome = reply.mutable_outcome();
          if (simulate) {
            const auto t0 = Clock::now();
            *outcome = solver->runner(input_of(a, *solver, baseline_hash), cancel);
            report.solver_s += std::chrono::duration<double>(Clock::now() - t0).count();
            ++report.simulated;
            heartbeat_if_due();
          } else {
            *outcome = answer;
            spread(*outcome, a.case_id());
          }
          outcome->set_study_key(a.study_key());
          outcome->set_case_id(a.case_id());
          outcome->set_attempt(a.attempt());
          outcome->set_worker_name("bench-" + std::to_string(first + static_cast<int>(i)));
          outcome->set_credit(1);
          sent[i][a.case_id()] = Clock::now();
          sockets[i].send(zmq::buffer(vivfarm::proto::encode_frame(reply)), zmq::send_flags::dontwait);
        }
      }
    }
    heartbeat_if_due();
  }
  report.unfinished = sockets.size() - finished;
  return report;
}

struct Figures {
  std::size_t cases = 0;
  double sustained_per_s = 0;     // between 10 % and 90 % of the acknowledgements
  double overall_per_s = 0;       // all cases over first to last acknowledgement
  double coordinator_cpu_us = 0;  // per result: user + system of the coordinator process
  double latency_p50_ms = 0, latency_p99_ms = 0;
  double solver_ms = 0;   // mean solver wall time per simulated case
  std::size_t front = 0;  // Pareto front size at the end
};

Figures run_once(const fs::path& dir, const Study& study, std::size_t cases, int connections, int credit,
                 bool simulate, const SolverInputs& solver, const vivfarm::wire::CaseOutcome& answer,
                 const BenchKeys* keys) {
  const fs::path db = dir / ("bench-" + std::to_string(connections) + (simulate ? "-sim" : "") +
                             (keys != nullptr ? "-curve" : "") + ".db");
  std::vector<vivfarm::study::CaseDef> subset(study.cases.begin(),
                                              study.cases.begin() + static_cast<long>(cases));
  {
    auto made = vivfarm::storage::StudyDb::create(db.string(), study.definition, subset, true);
    if (!made) {
      std::fprintf(stderr, "coordinator_bench: %s\n", made.error().message.c_str());
      std::exit(1);
    }
  }
  std::fflush(stdout);  // the child must not inherit unwritten output
  int pipe_fd[2];
  if (pipe(pipe_fd) != 0) std::exit(1);
  const pid_t child = fork();
  if (child == 0) {
    close(pipe_fd[0]);
    vivfarm::coordinator::CoordinatorConfig config;
    config.db_path = db.string();
    config.bind = "tcp://127.0.0.1:*";
    config.exit_when_done = true;
    config.farewell_ms = 2000;
    if (keys != nullptr) {
      config.curve_secret_key = keys->coordinator.secret_key;
      config.authorized_keys = {{keys->client.public_key, "bench"}};
    }
    auto opened = vivfarm::coordinator::Coordinator::open(config);
    if (!opened) _exit(2);
    const std::string endpoint = opened->endpoint() + "\n";
    if (write(pipe_fd[1], endpoint.data(), endpoint.size()) < 0) _exit(3);
    close(pipe_fd[1]);
    std::atomic<bool> stop{false};
    bool served = false;
    {
      vivfarm::coordinator::Coordinator coordinator = std::move(*opened);
      served = static_cast<bool>(coordinator.run(stop));
    }
    _exit(served ? 0 : 4);
  }
  close(pipe_fd[1]);
  std::string endpoint;
  char c;
  while (read(pipe_fd[0], &c, 1) == 1 && c != '\n') endpoint += c;
  close(pipe_fd[0]);
  const std::string baseline_hash = vivfarm::proto::content_hash(study.definition.baseline_deck_text);

  std::vector<DriverReport> reports(kDriverThreads);
  std::atomic<std::size_t> all_acks{0};
  std::vector<std::thread> threads;
  const int per_thread = connections / kDriverThreads;
  for (int t = 0; t < kDriverThreads; ++t) {
    const int count = t + 1 == kDriverThreads ? connections - per_thread * t : per_thread;
    threads.emplace_back([&, t, count] {
      reports[static_cast<std::size_t>(t)] = drive(endpoint, t * per_thread, count, credit, simulate, &solver,
                                                   baseline_hash, answer, all_acks, cases, keys);
    });
  }
  for (auto& t : threads) t.join();
  int status = 0;
  rusage usage{};
  wait4(child, &status, 0, &usage);

  Figures f;
  f.cases = cases;
  std::vector<Clock::time_point> acks;
  std::vector<double> latency;
  double solver_s = 0;
  std::size_t simulated = 0;
  for (const auto& r : reports) {
    if (r.unfinished > 0 || r.rejoins > 0) {
      std::fprintf(stderr, "coordinator_bench: %zu connections never told complete, %zu rejoins\n",
                   r.unfinished, r.rejoins);
    }
    acks.insert(acks.end(), r.acks.begin(), r.acks.end());
    latency.insert(latency.end(), r.ack_latency_s.begin(), r.ack_latency_s.end());
    solver_s += r.solver_s;
    simulated += r.simulated;
  }
  std::sort(acks.begin(), acks.end());
  std::sort(latency.begin(), latency.end());
  if (acks.size() >= 10) {
    const std::size_t a = acks.size() / 10, b = acks.size() * 9 / 10;
    f.sustained_per_s = static_cast<double>(b - a) / std::chrono::duration<double>(acks[b] - acks[a]).count();
    f.overall_per_s =
        static_cast<double>(acks.size()) / std::chrono::duration<double>(acks.back() - acks.front()).count();
  }
  if (!latency.empty()) {
    f.latency_p50_ms = 1e3 * latency[latency.size() / 2];
    f.latency_p99_ms = 1e3 * latency[latency.size() * 99 / 100];
  }
  const double cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                     1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  f.coordinator_cpu_us = 1e6 * cpu / static_cast<double>(cases);
  f.solver_ms = simulated > 0 ? 1e3 * solver_s / static_cast<double>(simulated) : 0;
  if (acks.size() != cases || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::fprintf(stderr, "coordinator_bench: %zu of %zu acknowledged, coordinator status %d\n", acks.size(),
                 cases, status);
  }
  auto reader = vivfarm::storage::StudyDb::open_read_only(db.string());
  if (reader) {
    auto snapshot = reader->load_snapshot();
    if (snapshot)
      f.front = vivfarm::results::rebuild_front(snapshot->cases, snapshot->results,
                                                snapshot->definition.objective_names.size())
                    .archive.size();
    auto counts = reader->state_counts();
    if (counts && counts->done != static_cast<std::int64_t>(cases)) {
      std::fprintf(stderr, "coordinator_bench: only %lld of %zu cases recorded done\n",
                   static_cast<long long>(counts->done), cases);
    }
  }
  return f;
}

std::vector<int> parse_list(const std::string& text) {
  std::vector<int> out;
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t comma = text.find(',', start);
    out.push_back(std::stoi(text.substr(start, comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Coordinator throughput with many worker connections"};
  int cases = 40000;
  int simulate_cases = 4000;
  double t_end = 0.002;
  std::string connection_list = "50,200";
  int credit = 2;
  std::string curve = "off";
  app.add_option("--cases", cases, "cases per run in answer mode")->capture_default_str();
  app.add_option("--simulate-cases", simulate_cases, "cases per run in simulate mode (0 = skip)")
      ->capture_default_str();
  app.add_option("--t-end", t_end, "simulated time per case, s")->capture_default_str();
  app.add_option("--connections", connection_list, "worker connections, comma separated")
      ->capture_default_str();
  app.add_option("--credit", credit, "cases in flight per connection")->capture_default_str();
  app.add_option("--curve", curve, "CurveZMQ on every connection: off, on, or both (each row twice)")
      ->check(CLI::IsMember({"off", "on", "both"}))
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  std::string pattern = (fs::temp_directory_path() / "vivfarm-bench-XXXXXX").string();
  if (mkdtemp(pattern.data()) == nullptr) return 1;
  const fs::path dir = pattern;
  const Study study = make_study(dir, std::max(cases, simulate_cases), t_end);
  const SolverInputs solver = parse_inputs(study.definition);

  // The answer mode's outcome: the baseline really simulated once.
  vivfarm::wire::CaseAssignment baseline;
  baseline.set_deck_hash(vivfarm::proto::content_hash(study.definition.baseline_deck_text));
  baseline.set_settings_json(vivfarm::study::settings_to_json(study.definition.settings));
  std::atomic<bool> cancel{false};
  const vivfarm::wire::CaseOutcome answer =
      solver.runner(input_of(baseline, solver, baseline.deck_hash()), cancel);

  std::printf("coordinator_bench: %d cores, credit %d per connection, t_end %g s\n",
              static_cast<int>(std::thread::hardware_concurrency()), credit, t_end);
  std::optional<BenchKeys> keys;
  if (curve != "off") {
    auto coordinator_pair = vivfarm::proto::new_curve_key_pair();
    auto client_pair = vivfarm::proto::new_curve_key_pair();
    if (!coordinator_pair || !client_pair) {
      std::fprintf(stderr, "coordinator_bench: %s\n",
                   (!coordinator_pair ? coordinator_pair : client_pair).error().message.c_str());
      return 1;
    }
    keys = BenchKeys{*coordinator_pair, *client_pair};
  }
  std::vector<const BenchKeys*> transports;
  if (curve != "on") transports.push_back(nullptr);
  if (curve != "off") transports.push_back(&*keys);
  std::printf("%-9s %5s %6s %7s %12s %10s %15s %8s %8s %10s %6s\n", "mode", "curve", "conns", "cases",
              "sustained/s", "overall/s", "coord CPU/case", "p50 ms", "p99 ms", "solver ms", "front");
  for (bool simulate : {false, true}) {
    const int n = simulate ? simulate_cases : cases;
    if (n <= 0) continue;
    for (int connections : parse_list(connection_list)) {
      for (const BenchKeys* transport : transports) {
        const Figures f = run_once(dir, study, static_cast<std::size_t>(n) + 1, connections, credit, simulate,
                                   solver, answer, transport);
        std::printf("%-9s %5s %6d %7zu %12.0f %10.0f %12.1f us %8.2f %8.2f %10.3f %6zu\n",
                    simulate ? "simulate" : "answer", transport != nullptr ? "on" : "off", connections,
                    f.cases, f.sustained_per_s, f.overall_per_s, f.coordinator_cpu_us, f.latency_p50_ms,
                    f.latency_p99_ms, f.solver_ms, f.front);
        std::fflush(stdout);
      }
    }
  }
  std::error_code ignored;
  fs::remove_all(dir, ignored);
  return 0;
}
