// `vivfarm coordinator --db FILE [--bind ENDPOINT]`: serves a study to workers
// over ZeroMQ until stopped (SIGINT / SIGTERM) or, with --exit-when-done,
// until every case has an outcome. docs/protocol.md.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>

#include "base/text_file.hpp"
#include "cli/command_registry.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/live_page_option.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "cli/study_token.hpp"
#include "coordinator/coordinator.hpp"
#include "proto/curve_keys.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::cli {
namespace {

std::atomic<bool> g_stop{false};
void on_coordinator_signal(int) { g_stop.store(true); }

struct CoordinatorArgs {
  std::string db;
  std::string bind = "tcp://127.0.0.1:5555";
  std::string endpoint_file;
  bool exit_when_done = false;
  bool fsync = false;
  double wall_limit_s = proto::kDefaultCaseWallLimitS;
  int same_failure_limit = 2;
  int worker_loss_limit = 3;
  std::string token_file;
  LivePageOption page;
  std::string key;              // its CURVE secret key file
  std::string authorized_keys;  // the public keys it admits
  bool insecure = false;
  std::uint64_t max_connections = proto::kDefaultMaxConnections;
  std::uint64_t max_buffered_mib = proto::kDefaultBufferedBudgetBytes >> 20;
};

// Written to a temporary name and renamed, so a reader never sees half of it.
bool write_endpoint_file(const std::string& path, const std::string& endpoint) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << endpoint << "\n";
    if (!out) return false;
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  return !ec;
}

int run_coordinator(const CoordinatorArgs& a) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.db, ec)) {
    std::cerr << "vivfarm coordinator: study database " << a.db << ": " << not_a_file(a.db)
              << (std::filesystem::exists(a.db, ec) ? "" : " (create it with `vivfarm study create`)")
              << "\n";
    return kExitBadInput;
  }
  auto inputs = database_files(a.db);
  inputs.emplace_back(a.token_file, "the token file");
  inputs.emplace_back(a.key, "the key file");
  inputs.emplace_back(a.authorized_keys, "the authorized-keys file");
  if (const std::string why = overwrites_input("--endpoint-file", a.endpoint_file, inputs); !why.empty()) {
    std::cerr << "vivfarm coordinator: " << why << "\n";
    return kExitBadInput;
  }
  // A file that is not a readable study is bad input; a study that cannot be
  // served (another coordinator holds it) is a runtime failure.
  if (auto probe = storage::StudyDb::open_read_only(a.db); !probe) {
    std::cerr << "vivfarm coordinator: " << probe.error().message << "\n";
    return exit_for_open(probe.error());
  }
  coordinator::CoordinatorConfig config;
  config.db_path = a.db;
  config.bind = a.bind;
  config.exit_when_done = a.exit_when_done;
  config.case_wall_limit_s = a.wall_limit_s;
  config.policy.same_failure_limit = a.same_failure_limit;
  config.policy.worker_loss_limit = a.worker_loss_limit;
  if (a.fsync) config.durability = storage::Durability::power_loss;
  config.max_connections = a.max_connections;
  config.max_buffered_bytes = a.max_buffered_mib << 20;
  auto token = study_token(a.token_file);
  if (!token) {
    std::cerr << "vivfarm coordinator: " << token.error().message << "\n";
    return kExitBadInput;
  }
  config.token = *token;
  proto::CurveClientKeys page_keys;  // the live page's, with CURVE
  if (const std::string why = a.page.check(config.token, inputs); !why.empty()) {
    std::cerr << "vivfarm coordinator: " << why << "\n";
    return kExitBadInput;
  }
  if (a.key.empty() != a.authorized_keys.empty()) {
    std::cerr << "vivfarm coordinator: give --key and --authorized-keys together (`vivfarm keys new`)\n";
    return kExitBadInput;
  }
  if (!a.key.empty()) {
    auto keys = proto::read_secret_key_file(a.key);
    if (!keys) {
      std::cerr << "vivfarm coordinator: " << keys.error().message << "\n";
      return kExitBadInput;
    }
    auto authorized = proto::read_authorized_keys(a.authorized_keys);
    if (!authorized) {
      std::cerr << "vivfarm coordinator: " << authorized.error().message << "\n";
      return kExitBadInput;
    }
    config.curve_secret_key = keys->secret_key;
    config.authorized_keys = std::move(*authorized);
    if (!a.page.http.empty()) {
      // The live page asks this coordinator's status socket like any client: with a key pair
      // of its own, made for this process and admitted beside the listed ones.
      auto page_pair = proto::new_curve_key_pair();
      if (!page_pair) {
        std::cerr << "vivfarm coordinator: " << page_pair.error().message << "\n";
        return kExitFailure;
      }
      page_keys = {keys->public_key, *page_pair};
      config.authorized_keys.push_back({page_pair->public_key, "the live page"});
    }
  } else if (!a.insecure && !coordinator::loopback_endpoint(a.bind)) {
    std::cerr << "vivfarm coordinator: refusing to serve " << a.bind
              << " in clear text: without keys anyone who reaches it could read the cases and forge "
                 "results. Give --key and --authorized-keys (`vivfarm keys new`), bind a loopback address "
                 "(tcp://127.0.0.1:PORT), or give --insecure to serve in clear on a network you trust\n";
    return kExitBadInput;
  }
  config.allow_insecure = a.insecure;
  auto opened = coordinator::Coordinator::open(config);
  if (!opened) {
    std::cerr << "vivfarm " << opened.error().message << "\n";
    return kExitFailure;
  }
  coordinator::Coordinator coord = std::move(*opened);
  auto page = a.page.start(config.token, a.db, coord.endpoint(), page_keys);
  if (!page) {
    std::cerr << "vivfarm coordinator: " << page.error().message << "\n";
    return kExitFailure;
  }
  std::printf("vivfarm coordinator: listening on %s\n", coord.endpoint().c_str());
  std::fflush(stdout);
  if (!a.endpoint_file.empty() && !write_endpoint_file(a.endpoint_file, coord.endpoint())) {
    std::cerr << "vivfarm coordinator: cannot write " << a.endpoint_file << "\n";
    return kExitFailure;
  }
  std::signal(SIGINT, on_coordinator_signal);
  std::signal(SIGTERM, on_coordinator_signal);
  Status served = coord.run(g_stop);
  if (!served) {
    std::cerr << "vivfarm " << served.error().message << "\n";
    return kExitFailure;
  }
  return kExitOk;
}

const RegisterCommand reg(30, "coordinator", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CoordinatorArgs>();
  auto* cmd = app.add_subcommand(
      "coordinator", "Serve a study to workers over ZeroMQ (ROUTER), recording every outcome in --db");
  cmd->add_option("--db", args->db, "study database (made by `vivfarm study create`)")
      ->required()
      ->check(file_name("a study database"));
  cmd->add_option("--bind", args->bind,
                  "endpoint to listen on: tcp://ADDRESS:PORT, ADDRESS an IP address, * (all) or an interface "
                  "name (not a "
                  "host name); PORT * takes a free port (printed on stdout)")
      ->capture_default_str()
      ->check(zmq_endpoint(true));
  cmd->add_option("--endpoint-file", args->endpoint_file,
                  "also write the bound endpoint to this file once listening")
      ->check(file_name("a file name"));
  cmd->add_flag("--exit-when-done", args->exit_when_done,
                "exit once every case is done or failed (default: keep serving)");
  cmd->add_option("--case-wall-limit", args->wall_limit_s,
                  "s of wall time a worker gives one case before reporting it timed out; 0 = none")
      ->capture_default_str()
      ->check(wall_limit_number());
  cmd->add_option("--same-failure-limit", args->same_failure_limit,
                  "a case failing this many times the same way (diverged, invalid, timeout) is "
                  "recorded failed")
      ->capture_default_str()
      ->transform(whole_number(1, 1000000, "a whole number from 1 to 1000000"));
  cmd->add_option("--worker-loss-limit", args->worker_loss_limit,
                  "a case whose worker is lost this many times is recorded failed (worker_lost)")
      ->capture_default_str()
      ->transform(whole_number(1, 1000000, "a whole number from 1 to 1000000"));
  cmd->add_option("--token-file", args->token_file,
                  "a file whose first line is the study's token: only workers that present it get cases "
                  "(default: the VIVFARM_TOKEN environment variable; neither: any worker may join)");
  args->page.add_to(cmd, true);
  cmd->add_option(
         "--key", args->key,
         "its CURVE secret key file (`vivfarm keys new`): serve encrypted, admitting only the keys in "
         "--authorized-keys")
      ->check(CLI::ExistingFile);
  cmd->add_option("--authorized-keys", args->authorized_keys,
                  "the public keys (one a line, as in NAME.pub) of the workers and status clients it admits")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--insecure", args->insecure,
                "serve in clear text, admitting any peer, on an endpoint other hosts reach (without it, only "
                "a loopback endpoint may go without keys)");
  cmd->add_option("--max-connections", args->max_connections,
                  "connections served at once (workers and status clients; 64 more are kept for status "
                  "clients); beyond it the newest are closed, and they retry; 0 = as many as the "
                  "process's file descriptors allow")
      ->capture_default_str()
      ->transform(whole_number(0, 10000000, "a whole number from 0 to 10000000"));
  cmd->add_option("--max-buffered-mib", args->max_buffered_mib,
                  "MiB that ZeroMQ may hold unread for all connections together; while more is held, the "
                  "connection holding most is closed (peers keeping the protocol hold kilobytes)")
      ->capture_default_str()
      ->transform(whole_number(1, 1000000, "a whole number from 1 to 1000000"));
  cmd->add_flag("--fsync", args->fsync,
                "fsync every commit (survives power loss; default survives any process crash)");
  cmd->footer(
      "Only one coordinator may serve a study at a time. Restarting it on the same --db\n"
      "resumes the study; workers reconnect by themselves.\n"
      "Exit codes: 0 stopped by SIGINT/SIGTERM or done (--exit-when-done), 1 runtime failure\n"
      "(cannot bind, study held by another coordinator, database commit failed), 2 bad input\n"
      "(no such database, or not a vivfarm study; clear text beyond loopback without --insecure).\n"
      "See docs/protocol.md and deploy/README.md (trust model).");
  cmd->callback([args, &exit_code] { exit_code = run_coordinator(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
