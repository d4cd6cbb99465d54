// `vivfarm worker --connect ENDPOINT [--jobs N]`: runs cases for a coordinator
// with the embedded solver until stopped (SIGINT / SIGTERM) or, with
// --until-done, until the coordinator reports the study complete.
#include <netdb.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>
#include <string>
#include <thread>

#include "cli/command_registry.hpp"
#include "cli/curve_options.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "cli/study_token.hpp"
#include "proto/protocol.hpp"
#include "worker/worker.hpp"

namespace vivfarm::cli {
namespace {

std::atomic<bool> g_stop{false};
void on_worker_signal(int) { g_stop.store(true); }

struct WorkerArgs {
  std::string connect;
  int jobs = 1;
  int prefetch = proto::kDefaultPrefetch;
  std::string name;
  bool until_done = false;
  std::string token_file;
  CurveClientArgs curve;
};

// What one getaddrinfo says of `host`: its error code (0 when it resolves), and whether any
// address it gave is IPv4.
struct Resolved {
  int rc = 0;
  bool ipv4 = false;
};

Resolved resolve(const std::string& host) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  Resolved r;
  r.rc = getaddrinfo(host.c_str(), nullptr, &hints, &found);
  for (const addrinfo* a = found; a != nullptr; a = a->ai_next) r.ipv4 = r.ipv4 || a->ai_family == AF_INET;
  if (found != nullptr) freeaddrinfo(found);
  return r;
}

// ZeroMQ resolves a connect's host by itself, again and again, and says nothing when it cannot:
// the worker only hears no coordinator. One look says why, if that is why: on a thread of its
// own, since a resolver that does not answer holds it for seconds. A host with IPv6 addresses
// only is not reached either: the worker's socket takes IPv6 for a bracketed address alone.
void warn_if_unresolved(const std::string& endpoint) {
  if (endpoint.rfind("tcp://", 0) != 0 || endpoint.find(';') != std::string::npos)
    return;  // ipc, or a source address
  const std::size_t colon = endpoint.rfind(':');
  const std::string host = endpoint.substr(6, colon - 6);
  if (host.empty() || host.front() == '[') return;  // an IPv6 address, taken as it is
  // The thread holds the logger, so a warning that comes as the worker exits still has one.
  std::thread([host, endpoint, logger = spdlog::default_logger()] {
    const Resolved r = resolve(host);
    if (r.rc != 0)
      logger->warn(
          "worker: the host '{}' of {} does not resolve now ({}); retrying as if no coordinator answered",
          host, endpoint, gai_strerror(r.rc));
    else if (!r.ipv4)
      logger->warn(
          "worker: the host '{}' of {} has IPv6 addresses only; give one in brackets (tcp://[ADDRESS]:PORT)",
          host, endpoint);
  }).detach();
}

int run_worker(const WorkerArgs& a) {
  worker::WorkerConfig config;
  config.connect = a.connect;
  config.jobs = a.jobs;
  config.prefetch = a.prefetch;
  config.name = a.name;
  config.until_done = a.until_done;
  auto token = study_token(a.token_file);
  if (!token) {
    std::cerr << "vivfarm worker: " << token.error().message << "\n";
    return kExitBadInput;
  }
  config.token = *token;
  auto keys = proto::read_client_keys(a.curve.server_key, a.curve.key);
  if (!keys) {
    std::cerr << "vivfarm worker: " << keys.error().message << "\n";
    return kExitBadInput;
  }
  config.curve = *keys;
  warn_if_unresolved(a.connect);
  auto made = worker::Worker::create(config);
  if (!made) {
    std::cerr << "vivfarm " << made.error().message << "\n";
    return kExitBadInput;
  }
  std::signal(SIGINT, on_worker_signal);
  std::signal(SIGTERM, on_worker_signal);
  Status served = made->run(g_stop);
  if (!served) {
    std::cerr << "vivfarm " << served.error().message << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

const RegisterCommand reg(40, "worker", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<WorkerArgs>();
  auto* cmd =
      app.add_subcommand("worker", "Run cases for a coordinator (ZeroMQ DEALER) with the embedded solver");
  cmd->add_option("--connect", args->connect, "coordinator endpoint, e.g. tcp://127.0.0.1:5555")
      ->required()
      ->check(zmq_endpoint(false));
  cmd->add_option("--jobs", args->jobs, "solver threads (cases run at once)")
      ->capture_default_str()
      ->transform(whole_number(1, 1024, "a whole number from 1 to 1024"));
  cmd->add_option("--prefetch", args->prefetch,
                  "cases held beyond --jobs so that no thread waits for its next case")
      ->capture_default_str()
      ->transform(whole_number(0, 1024, "a whole number from 0 to 1024"));
  cmd->add_option("--name", args->name, "name in logs and the database (default host:pid)")
      ->check(non_empty("a name"));
  cmd->add_flag("--until-done", args->until_done, "exit when the coordinator reports the study complete");
  cmd->add_option(
      "--token-file", args->token_file,
      "a file whose first line is the coordinator's token (default: the VIVFARM_TOKEN environment "
      "variable)");
  add_curve_client_options(cmd, args->curve);
  cmd->footer(
      "The worker never touches the database. If the coordinator goes away it reconnects\n"
      "with back-off (100 ms doubling to 4 s) and re-sends outcomes not yet acknowledged.\n"
      "Exit codes: 0 stopped by SIGINT/SIGTERM or the study is complete (--until-done),\n"
      "1 refused by the coordinator (protocol version, token) or a ZeroMQ error (no file descriptors left, "
      "say),\n"
      "2 bad arguments. A host that does not resolve is warned of once and retried like an absent "
      "coordinator.\n"
      "See docs/protocol.md.");
  cmd->callback([args, &exit_code] { exit_code = run_worker(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
