#include "launch/local_farm.hpp"

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

#include "coordinator/status_client.hpp"
#include "launch/child_log.hpp"
#include "launch/child_process.hpp"

namespace vivfarm::launch {
namespace {

using Clock = std::chrono::steady_clock;

// Status requests: a worker's exit 0 waits for the answer longer than a progress line does.
constexpr std::chrono::milliseconds kConfirmTimeout{1000};
constexpr std::chrono::milliseconds kProgressTimeout{500};
constexpr std::chrono::milliseconds kEndpointPoll{20};

// A double as text that reads back to the same value (std::to_string keeps 6 decimals:
// a limit of 1e-7 s became "0.000000", which means none).
std::string exact_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::vector<std::string> coordinator_args(const FarmPlan& plan, const std::string& endpoint_file) {
  std::vector<std::string> args{"coordinator",     "--db",       plan.db,
                                "--bind",          plan.bind,    "--exit-when-done",
                                "--endpoint-file", endpoint_file};
  if (plan.case_wall_limit_s) {
    args.push_back("--case-wall-limit");
    args.push_back(exact_text(*plan.case_wall_limit_s));
  }
  if (!plan.http.empty()) {
    args.insert(args.end(), {"--http", plan.http, "--http-url-file", http_url_file_of(plan.db)});
  }
  if (!plan.coordinator_key.empty())
    args.insert(args.end(), {"--key", plan.coordinator_key, "--authorized-keys", plan.authorized_keys});
  return args;
}

std::vector<std::string> worker_args(const FarmPlan& plan, const std::string& endpoint) {
  std::vector<std::string> args{"worker",      "--connect", endpoint, "--jobs", std::to_string(plan.jobs),
                                "--until-done"};
  if (!plan.client_key.empty())
    args.insert(args.end(), {"--server-key", plan.coordinator_pub, "--key", plan.client_key});
  return args;
}

class LocalFarm {
 public:
  LocalFarm(const FarmPlan& plan, FarmObserver& observer, const std::atomic<bool>& stop, ChildLog log)
      : plan_(plan),
        observer_(observer),
        stop_(stop),
        log_(std::move(log)),
        endpoint_file_(endpoint_file_of(plan.db)) {
    std::error_code ec;
    std::filesystem::remove(endpoint_file_, ec);  // an earlier coordinator's
    std::filesystem::remove(http_url_file_of(plan.db), ec);
    outcome_.restart_limit = restarts_left_ = plan.workers * plan.limits.restarts_per_worker;
  }
  LocalFarm(const LocalFarm&) = delete;
  LocalFarm& operator=(const LocalFarm&) = delete;
  ~LocalFarm() { stop_all(); }

  Expected<FarmOutcome> run();

 private:
  std::optional<std::string> wait_for_endpoint();
  Status restart(std::size_t worker, int code);
  Expected<FarmOutcome> finish(FarmEnd end);
  std::vector<ChildProcess*> workers();
  void stop_all();

  const FarmPlan& plan_;
  FarmObserver& observer_;
  const std::atomic<bool>& stop_;
  ChildLog log_;
  const std::string endpoint_file_;
  ChildProcess coordinator_;
  std::vector<ChildProcess> workers_;
  std::vector<std::string> worker_args_;
  int restarts_left_ = 0;
  FarmOutcome outcome_;
  proto::CurveClientKeys keys_;  // for status requests
};

// The endpoint once the coordinator has written it (tcp://...:* picks a port); nullopt
// when the run ends first, with outcome_ saying why.
std::optional<std::string> LocalFarm::wait_for_endpoint() {
  const auto started = Clock::now();
  for (;;) {
    if (const auto code = coordinator_.poll()) {
      outcome_.end = FarmEnd::coordinator_quit_early;
      outcome_.coordinator_code = *code;
      outcome_.last_log_line = log_.last_line();
      return std::nullopt;
    }
    if (stop_.load() || Clock::now() - started > plan_.limits.startup) {
      outcome_.end = stop_.load() ? FarmEnd::interrupted : FarmEnd::coordinator_not_listening;
      return std::nullopt;
    }
    std::string endpoint;
    std::ifstream in(endpoint_file_);
    std::getline(in, endpoint);
    if (!endpoint.empty()) return endpoint;
    std::this_thread::sleep_for(kEndpointPoll);
  }
}

Expected<FarmOutcome> LocalFarm::run() {
  if (!plan_.client_key.empty()) {
    auto keys = proto::read_client_keys(plan_.coordinator_pub, plan_.client_key);
    if (!keys) return keys.error();
    keys_ = *keys;
  }
  auto coordinator = ChildProcess::start(plan_.program, coordinator_args(plan_, endpoint_file_), log_.fd());
  if (!coordinator) return coordinator.error();
  coordinator_ = std::move(*coordinator);
  const std::optional<std::string> endpoint = wait_for_endpoint();
  if (!endpoint) return finish(outcome_.end);
  outcome_.listened = true;
  observer_.listening(*endpoint);
  worker_args_ = worker_args(plan_, *endpoint);
  for (int i = 0; i < plan_.workers; ++i) {
    auto worker = ChildProcess::start(plan_.program, worker_args_, log_.fd());
    if (!worker) return worker.error();
    workers_.push_back(std::move(*worker));
  }

  int told_done = 0;                    // workers that left because the study is complete
  std::vector<std::size_t> to_confirm;  // workers that exited 0, until the coordinator says why
  bool coordinator_stopped = false;
  for (;;) {
    // Every worker has heard the study is complete: the coordinator's farewell time (for
    // workers that might still come back) is not needed.
    if (told_done == plan_.workers && !coordinator_stopped) {
      coordinator_.signal(SIGTERM);
      coordinator_stopped = true;
    }
    if (stop_.load()) return finish(FarmEnd::interrupted);
    if (const auto code = coordinator_.poll()) {
      outcome_.coordinator_code = *code;
      break;
    }
    for (std::size_t i = 0; i < workers_.size(); ++i) {
      if (!workers_[i].running()) continue;
      const auto code = workers_[i].poll();
      if (!code) continue;
      // Exit 0 is a worker told the study is complete, or one stopped by a signal from
      // outside (it also exits 0): the coordinator says which, below. Anything else died.
      if (*code == 0) {
        to_confirm.push_back(i);
      } else if (const Status started = restart(i, *code); !started) {
        return started.error();
      }
    }
    if (!to_confirm.empty()) {
      // Unanswered (a busy coordinator): asked again on the next pass.
      if (const auto p = ask_progress(*endpoint, kConfirmTimeout, &keys_); p) {
        for (const std::size_t i : to_confirm) {
          if (p->complete()) {
            ++told_done;
          } else if (const Status started = restart(i, 0); !started) {
            return started.error();
          }
        }
        to_confirm.clear();
      }
    }
    // No worker left and none to start, while the study is not complete (no worker was
    // told so): the coordinator would wait for workers forever.
    const bool any_running =
        std::any_of(workers_.begin(), workers_.end(), [](const ChildProcess& w) { return w.running(); });
    if (!any_running && told_done == 0 && to_confirm.empty()) return finish(FarmEnd::workers_used_up);
    if (const auto p = ask_progress(*endpoint, kProgressTimeout, &keys_); p) observer_.progress(*p);
    std::this_thread::sleep_for(plan_.limits.poll);
  }
  // Workers leave by themselves once told the study is complete; after a coordinator that
  // failed they would wait for it, so they are stopped at once.
  const bool done = outcome_.coordinator_code == 0;
  if (done) {
    stop_children(workers(), plan_.limits.worker_exit, plan_.limits.term, &stop_);
  } else {
    terminate_children(workers(), plan_.limits.term, &stop_);
  }
  return finish(done ? FarmEnd::coordinator_done : FarmEnd::coordinator_failed);
}

Status LocalFarm::restart(std::size_t worker, int code) {
  const int number = static_cast<int>(worker) + 1;
  if (restarts_left_ <= 0) {
    observer_.worker_exited(number, code, false);
    return ok_status();
  }
  --restarts_left_;
  ++outcome_.restarts;
  observer_.worker_exited(number, code, true);
  auto started = ChildProcess::start(plan_.program, worker_args_, log_.fd());
  if (!started) return started.error();
  workers_[worker] = std::move(*started);
  return ok_status();
}

Expected<FarmOutcome> LocalFarm::finish(FarmEnd end) {
  outcome_.end = end;
  stop_all();
  return outcome_;
}

std::vector<ChildProcess*> LocalFarm::workers() {
  std::vector<ChildProcess*> out;
  for (ChildProcess& w : workers_) out.push_back(&w);
  return out;
}

void LocalFarm::stop_all() {
  std::vector<ChildProcess*> all = workers();
  all.push_back(&coordinator_);
  terminate_children(all, plan_.limits.term, &stop_);
  log_.close();
  std::error_code ec;
  std::filesystem::remove(endpoint_file_, ec);  // its coordinator is gone
  std::filesystem::remove(http_url_file_of(plan_.db), ec);
}

}  // namespace

std::string endpoint_file_of(const std::string& db) { return db + ".endpoint"; }
std::string http_url_file_of(const std::string& db) { return db + ".http-url"; }

Expected<FarmOutcome> run_local_farm(const FarmPlan& plan, FarmObserver& observer,
                                     const std::atomic<bool>& stop) noexcept {
  try {
    if (plan.workers < 1 || plan.jobs < 1)
      return Error{"a farm on " + plan.db + " needs at least one worker and one job per worker (got " +
                   std::to_string(plan.workers) + " x " + std::to_string(plan.jobs) + ")"};
    auto log = ChildLog::open(plan.log);
    if (!log) return log.error();
    LocalFarm farm(plan, observer, stop, std::move(*log));
    return farm.run();
  } catch (const std::exception& e) {
    return Error{"the farm on " + plan.db + " stopped: " + e.what()};
  } catch (...) {
    return Error{"the farm on " + plan.db + " stopped on an unknown exception"};
  }
}

}  // namespace vivfarm::launch
