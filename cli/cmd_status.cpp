// `vivfarm status --db FILE [--json]`: a study's standing read from its
// database (read-only, beside a running coordinator); `--connect ENDPOINT`:
// a running coordinator's live view (workers, rate, ETA, rejected frames).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cli/command_registry.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/number_checks.hpp"
#include "coordinator/status_client.hpp"
#include "results/study_front.hpp"
#include "storage/study_db.hpp"
#include "study/case_json.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::cli {
namespace {

struct StatusArgs {
  std::string db;
  std::string connect;
  bool json = false;
  double timeout_s = 5.0;
};

// "t_end 10 s, scheme auto, P2P1..3 at z -5 -10 -19 m over [0, 10] s" from the stored settings.
std::string settings_line(const study::StudySettings& s) {
  const auto number = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%g", v);
    return std::string(buf);
  };
  std::string line = "t_end " + number(s.t_end) + " s, scheme " + s.scheme;
  if (s.dt) line += ", dt " + number(*s.dt) + " s";
  const std::size_t n = s.sensor_z.size();
  line += ", P2P1" + (n > 1 ? ".." + std::to_string(n) : std::string()) + " at z";
  for (double z : s.sensor_z) line += " " + number(z);
  line += " m over [" + number(s.window[0]) + ", " + number(s.window[1]) + "] s";
  return line;
}

int status_from_db(const StatusArgs& a) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.db, ec)) {
    std::cerr << "vivfarm status: study database " << a.db << ": no such file\n";
    return kExitBadInput;
  }
  auto db = storage::StudyDb::open_read_only(a.db);
  if (!db) {
    std::cerr << "vivfarm status: " << db.error().message << "\n";
    return kExitBadInput;
  }
  auto snapshot = db->load_snapshot();
  if (!snapshot) {
    std::cerr << "vivfarm status: " << snapshot.error().message << "\n";
    return kExitFailure;
  }
  const storage::StateCounts counts = storage::count_states(snapshot->cases);
  const storage::CaseRecord* selected = nullptr;
  bool baseline_done = false;
  const storage::CaseRecord* baseline_failed = nullptr;
  const results::StudyFront front =
      results::rebuild_front(snapshot->cases, snapshot->results, snapshot->definition.objective_names.size());
  for (const storage::CaseRecord& c : snapshot->cases) {
    if (c.definition.is_baseline() && c.state == storage::CaseState::done) baseline_done = true;
    if (c.definition.is_baseline() && c.state == storage::CaseState::failed) baseline_failed = &c;
    if (front.selected && c.definition.id == *front.selected) selected = &c;
  }
  // What every case runs with: the P2P columns are these sensors, over this window.
  const nlohmann::json settings =
      nlohmann::json::parse(study::settings_to_json(snapshot->definition.settings));
  if (a.json) {
    nlohmann::json out;
    out["source"] = "database";
    out["db"] = a.db;
    out["cases"] = {{"total", counts.total()},
                    {"done", counts.done},
                    {"failed", counts.failed},
                    {"running", counts.leased},
                    {"pending", counts.pending}};
    out["complete"] = counts.pending == 0 && counts.leased == 0;
    out["baseline_done"] = baseline_done;
    out["baseline_failed"] = baseline_failed != nullptr;
    out["front_size"] = front.archive.size();
    out["settings"] = settings;
    if (selected != nullptr) {
      out["selected"] = {
          {"case_id", selected->definition.id},
          {"design", nlohmann::json::parse(study::design_to_json(selected->definition.design))}};
    } else {
      out["selected"] = nullptr;
    }
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  std::printf("study %s\n", a.db.c_str());
  std::printf("  cases     %lld total: %lld done, %lld failed, %lld running, %lld pending%s\n",
              static_cast<long long>(counts.total()), static_cast<long long>(counts.done),
              static_cast<long long>(counts.failed), static_cast<long long>(counts.leased),
              static_cast<long long>(counts.pending),
              counts.pending == 0 && counts.leased == 0 ? " (complete)" : "");
  if (baseline_failed != nullptr) {
    std::printf("  baseline  failed (%s): %s\n", baseline_failed->failure_kind.c_str(),
                baseline_failed->failure_message.c_str());
  } else {
    std::printf("  baseline  %s\n", baseline_done ? "done" : "not done yet");
  }
  std::printf("  run       %s\n", settings_line(snapshot->definition.settings).c_str());
  std::printf("  front     %zu designs\n", front.archive.size());
  if (selected != nullptr) {
    std::printf("  selected  case %lld %s\n", static_cast<long long>(selected->definition.id),
                study::design_to_json(selected->definition.design).c_str());
  } else {
    std::printf("  selected  none yet (needs the baseline and a design result)\n");
  }
  return kExitOk;
}

int status_live(const StatusArgs& a) {
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(a.timeout_s * 1000));
  auto reply = coordinator::request_live_status(a.connect, timeout);
  if (!reply) {
    std::cerr << "vivfarm status: " << reply.error().message << "\n";
    return kExitFailure;
  }
  const wire::StatusReply& s = *reply;
  const wire::RejectedFrames& r = s.rejected();
  if (a.json) {
    nlohmann::json out;
    out["source"] = "coordinator";
    out["endpoint"] = a.connect;
    out["study_key"] = s.study_key();
    out["cases"] = {{"total", s.cases_total()},
                    {"done", s.done()},
                    {"failed", s.failed()},
                    {"running", s.running()},
                    {"pending", s.pending()}};
    out["complete"] = s.pending() == 0 && s.running() == 0;
    out["workers_alive"] = s.workers_alive();
    out["worker_slots"] = s.worker_slots();
    out["results_per_s"] = s.results_per_s();
    out["eta_s"] = s.eta_s();
    out["front_size"] = s.front_size();
    out["selected_case"] = s.selected_case() >= 0 ? nlohmann::json(s.selected_case()) : nullptr;
    out["rejected_frames"] = {{"malformed", r.malformed()},
                              {"oversized", r.oversized()},
                              {"wrong_version", r.wrong_version()},
                              {"unexpected", r.unexpected()},
                              {"unauthorized", r.unauthorized()}};
    out["duplicates"] = s.duplicates();
    out["retries"] = s.retries();
    out["uptime_s"] = s.uptime_s();
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  std::printf("coordinator %s (up %.1f s)\n", a.connect.c_str(), s.uptime_s());
  std::printf("  cases     %llu total: %llu done, %llu failed, %llu running, %llu pending\n",
              static_cast<unsigned long long>(s.cases_total()), static_cast<unsigned long long>(s.done()),
              static_cast<unsigned long long>(s.failed()), static_cast<unsigned long long>(s.running()),
              static_cast<unsigned long long>(s.pending()));
  std::printf("  workers   %u alive, %u solver threads\n", s.workers_alive(), s.worker_slots());
  if (s.eta_s() >= 0) {
    std::printf("  rate      %.2f results/s, ETA %.0f s\n", s.results_per_s(), s.eta_s());
  } else {
    std::printf("  rate      %.2f results/s, ETA unknown\n", s.results_per_s());
  }
  std::printf("  front     %llu designs, selected %s\n", static_cast<unsigned long long>(s.front_size()),
              s.selected_case() >= 0 ? ("case " + std::to_string(s.selected_case())).c_str() : "none yet");
  std::printf(
      "  rejected  %llu malformed, %llu oversized, %llu wrong version, %llu unexpected, %llu unauthorized\n",
      static_cast<unsigned long long>(r.malformed()), static_cast<unsigned long long>(r.oversized()),
      static_cast<unsigned long long>(r.wrong_version()), static_cast<unsigned long long>(r.unexpected()),
      static_cast<unsigned long long>(r.unauthorized()));
  std::printf("  ignored   %llu late or duplicate outcomes; %llu cases retried\n",
              static_cast<unsigned long long>(s.duplicates()), static_cast<unsigned long long>(s.retries()));
  return kExitOk;
}

const RegisterCommand reg(50, "status", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<StatusArgs>();
  auto* cmd = app.add_subcommand(
      "status", "Show a study's progress, from its database or from its running coordinator");
  auto* db =
      cmd->add_option("--db", args->db,
                      "study database, read-only (safe while a coordinator runs, on the coordinator's host)");
  auto* connect =
      cmd->add_option("--connect", args->connect, "a running coordinator's endpoint, for its live view")
          ->check(zmq_endpoint(false));
  db->excludes(connect);
  cmd->add_flag("--json", args->json, "print one JSON object instead of a table");
  cmd->add_option("--timeout", args->timeout_s, "s to wait for the coordinator's answer")
      ->capture_default_str()
      ->check(finite_number(0, true, "a number of seconds > 0, at most 1e6", 1e6));
  cmd->footer(
      "From --db: cases done/running/pending/failed, the run settings, the front size and the selected "
      "design.\n"
      "From --connect: also workers alive, solver threads, results/s, ETA and rejected frames.\n"
      "Running counts the cases handed to workers: being solved, or queued in a worker's\n"
      "prefetch. In the database of a stopped coordinator they stay running until it resumes\n"
      "and hands them out again.\n"
      "Exit codes: 0 ok, 1 no answer from the coordinator or unreadable database contents,\n"
      "2 bad input (neither --db nor --connect, no such database).");
  cmd->callback([args, &exit_code] {
    if (args->db.empty() == args->connect.empty()) {
      std::cerr << "vivfarm status: give --db FILE or --connect ENDPOINT\n";
      exit_code = kExitBadInput;
      return;
    }
    exit_code = args->db.empty() ? status_live(*args) : status_from_db(*args);
  });
});

}  // namespace
}  // namespace vivfarm::cli
