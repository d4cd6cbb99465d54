// `vivfarm status --db FILE [--json]`: a study's standing read from its
// database (read-only, beside a running coordinator); `--connect ENDPOINT`:
// a running coordinator's live view (workers, rate, ETA, rejected frames).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "base/text_file.hpp"
#include "cli/command_registry.hpp"
#include "cli/curve_options.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/number_checks.hpp"
#include "coordinator/status_client.hpp"
#include "results/objectives.hpp"
#include "results/robust_summary.hpp"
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
  CurveClientArgs curve;  // --connect to a coordinator with keys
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

// A number, or null for a NaN or infinity.
nlohmann::json json_number(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

std::string pct(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.1f", v);
  return buf;
}

// "|E_drag| -12.3 % [-18.0, -6.5], ..." (the interval in a robust study only).
std::string change_line(const std::vector<std::string>& names,
                        const std::vector<results::RobustStudy::Change>& change, bool intervals) {
  std::string line;
  for (std::size_t k = 0; k < change.size() && k < names.size(); ++k) {
    if (k > 0) line += ", ";
    line += names[k] + " " + pct(change[k].pct) + " %";
    if (intervals && std::isfinite(change[k].low))
      line += " [" + pct(change[k].low) + ", " + pct(change[k].high) + "]";
  }
  return line.empty() ? "not known yet" : line;
}

nlohmann::json robust_json(const results::RobustSummary& r) {
  nlohmann::json out;
  out["races"] = r.races;
  out["round"] = r.round;
  out["designs"] = r.designs;
  out["designs_in_race"] = r.designs_in_race;
  out["scenarios_per_design"] = r.scenarios_per_design;
  out["runs_done"] = r.runs_done;
  out["runs_planned"] = r.runs_planned;
  out["budget"] = r.budget;
  out["budget_left"] = r.budget > 0 ? nlohmann::json(std::max<std::int64_t>(0, r.budget - r.runs_planned))
                                    : nlohmann::json(nullptr);
  out["ending"] = r.ending ? nlohmann::json(results::to_string(*r.ending)) : nlohmann::json(nullptr);
  out["confidence"] = r.confidence;
  out["selected_norm"] = json_number(r.norm);
  out["selected_norm_se"] = json_number(r.norm_se);
  out["p_best"] = r.p_best;
  out["resolved"] = r.resolved;
  out["indistinguishable"] = r.indistinguishable;
  out["runner_up"] = r.runner_up ? nlohmann::json(*r.runner_up) : nlohmann::json(nullptr);
  return out;
}

void print_robust(const results::RobustSummary& r, const study::StudyDefinition& def) {
  if (r.races) {
    std::printf("  race      round %d: %lld of %lld designs in the race, %lld scenarios each; %s\n", r.round,
                static_cast<long long>(r.designs_in_race), static_cast<long long>(r.designs),
                static_cast<long long>(r.scenarios_per_design),
                r.ending ? (std::string("ended: ") + results::to_string(*r.ending)).c_str() : "running");
  } else {
    std::printf("  scenarios %lld per design, %lld designs\n", static_cast<long long>(r.scenarios_per_design),
                static_cast<long long>(r.designs));
  }
  std::printf("  runs      %lld done of %lld planned%s\n", static_cast<long long>(r.runs_done),
              static_cast<long long>(r.runs_planned),
              r.budget > 0 ? (", budget " + std::to_string(r.budget) + " (" +
                              std::to_string(std::max<std::int64_t>(0, r.budget - r.runs_planned)) + " left)")
                                 .c_str()
                           : "");
  if (r.selected) {
    char norm[96];
    std::snprintf(norm, sizeof norm, "norm %.4g +- %.2g (se), probability best %.2f", r.norm, r.norm_se,
                  r.p_best);
    std::string told;
    for (std::size_t k = 0; k < r.indistinguishable.size() && k < 8; ++k)
      told += (k ? ", " : "") + std::to_string(r.indistinguishable[k]);
    if (r.indistinguishable.size() > 8) told += ", ...";
    std::printf("  choice    design %lld, %s: %s%s%s\n", static_cast<long long>(*r.selected), norm,
                r.resolved ? "resolved" : "not resolved",
                r.indistinguishable.empty() ? "" : "; cannot be told from ", told.c_str());
  }
  (void)def;
}

int status_from_db(const StatusArgs& a) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.db, ec)) {
    std::cerr << "vivfarm status: study database " << a.db << ": " << not_a_file(a.db) << "\n";
    return kExitBadInput;
  }
  auto db = storage::StudyDb::open_read_only(a.db);
  if (!db) {
    std::cerr << "vivfarm status: " << db.error().message << "\n";
    return exit_for_open(db.error());
  }
  auto snapshot = db->load_snapshot();
  if (!snapshot) {
    std::cerr << "vivfarm status: " << snapshot.error().message << "\n";
    return kExitFailure;
  }
  const study::StudyDefinition& def = snapshot->definition;
  const storage::StateCounts counts = storage::count_states(snapshot->cases);
  bool baseline_done = false;
  const storage::CaseRecord* baseline_failed = nullptr;
  for (const storage::CaseRecord& c : snapshot->cases) {
    if (c.definition.is_baseline() && c.state == storage::CaseState::done) baseline_done = true;
    if (c.definition.is_baseline() && c.state == storage::CaseState::failed) baseline_failed = &c;
  }
  // The selected design: its definition, and its change against the baseline per objective.
  std::size_t front_size = 0;
  const study::CaseDef* selected = nullptr;
  std::vector<results::RobustStudy::Change> change;
  std::optional<results::RobustSummary> robust;
  if (def.robust) {
    auto summary = results::summarize_robust(*snapshot);
    if (!summary) {
      std::cerr << "vivfarm status: " << a.db << ": " << summary.error().message << "\n";
      return kExitFailure;
    }
    robust = std::move(*summary);
    auto study = results::RobustStudy::from_snapshot(*snapshot);
    front_size = study->front().size();
    if (robust->selected)
      for (const storage::CaseRecord& c : snapshot->cases)
        if (c.definition.design_id == *robust->selected && !selected) selected = &c.definition;
    change = robust->change;
  } else {
    const results::StudyFront front =
        results::rebuild_front(snapshot->cases, snapshot->results, def.objective_names.size());
    front_size = front.archive.size();
    for (const storage::CaseRecord& c : snapshot->cases)
      if (front.selected && c.definition.id == *front.selected) selected = &c.definition;
    if (selected && front.baseline) {
      for (const storage::CaseResult& r : snapshot->results) {
        if (r.case_id != selected->id) continue;
        const results::Objectives j = results::objectives_of(r.metrics);
        for (std::size_t k = 0; k < j.size() && k < front.baseline->size(); ++k) {
          const double pct = results::normalised_percent(j[k], (*front.baseline)[k]);
          change.push_back({pct, pct, pct});
        }
      }
    }
  }
  const bool complete =
      counts.pending == 0 && counts.leased == 0 && (!robust || robust->ending || !robust->races);
  // What every case runs with: the P2P columns are these sensors, over this window.
  const nlohmann::json settings = nlohmann::json::parse(study::settings_to_json(def.settings));
  if (a.json) {
    nlohmann::json out;
    out["source"] = "database";
    out["db"] = a.db;
    out["cases"] = {{"total", counts.total()},
                    {"done", counts.done},
                    {"failed", counts.failed},
                    {"running", counts.leased},
                    {"pending", counts.pending}};
    out["complete"] = complete;
    out["baseline_done"] = baseline_done;
    out["baseline_failed"] = baseline_failed != nullptr;
    out["front_size"] = front_size;
    out["settings"] = settings;
    if (selected != nullptr) {
      nlohmann::json changes = nlohmann::json::object();
      for (std::size_t k = 0; k < change.size() && k < def.objective_names.size(); ++k) {
        nlohmann::json c = {{"pct", json_number(change[k].pct)}};
        if (robust) {
          c["low"] = json_number(change[k].low);
          c["high"] = json_number(change[k].high);
        }
        changes[def.objective_names[k]] = c;
      }
      out["selected"] = {{robust ? "design_id" : "case_id", robust ? selected->design_id : selected->id},
                         {"design", nlohmann::json::parse(study::design_to_json(selected->design))},
                         {"change_against_baseline", changes}};
    } else {
      out["selected"] = nullptr;
    }
    if (robust) out["robust"] = robust_json(*robust);
    std::cout << out.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    return kExitOk;
  }
  std::printf("study %s\n", a.db.c_str());
  std::printf("  cases     %lld total: %lld done, %lld failed, %lld running, %lld pending%s\n",
              static_cast<long long>(counts.total()), static_cast<long long>(counts.done),
              static_cast<long long>(counts.failed), static_cast<long long>(counts.leased),
              static_cast<long long>(counts.pending), complete ? " (complete)" : "");
  if (baseline_failed != nullptr) {
    std::printf("  baseline  failed (%s): %s\n", baseline_failed->failure_kind.c_str(),
                baseline_failed->failure_message.c_str());
  } else {
    std::printf("  baseline  %s\n", baseline_done ? "done" : "not done yet");
  }
  std::printf("  run       %s\n", settings_line(def.settings).c_str());
  if (robust) print_robust(*robust, def);
  std::printf("  front     %zu designs\n", front_size);
  if (selected != nullptr) {
    std::printf("  selected  %s %lld %s\n", robust ? "design" : "case",
                static_cast<long long>(robust ? selected->design_id : selected->id),
                study::design_to_json(selected->design).c_str());
    std::printf("  change    %s\n", change_line(def.objective_names, change, robust.has_value()).c_str());
  } else {
    std::printf("  selected  none yet (needs the baseline and a design result)\n");
  }
  return kExitOk;
}

int status_live(const StatusArgs& a) {
  const auto timeout = std::chrono::milliseconds(static_cast<long long>(a.timeout_s * 1000));
  auto keys = proto::read_client_keys(a.curve.server_key, a.curve.key);
  if (!keys) {
    std::cerr << "vivfarm status: " << keys.error().message << "\n";
    return kExitBadInput;
  }
  auto reply = coordinator::request_live_status(a.connect, timeout, *keys);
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
                              {"unauthorized", r.unauthorized()},
                              {"refused_keys", r.refused_keys()},
                              {"outcomes_not_held", r.outcomes_not_held()},
                              {"outcomes_invalid", r.outcomes_invalid()},
                              {"silent_connections", r.silent_connections()},
                              {"hoarding_connections", r.hoarding_connections()},
                              {"connections_beyond_limit", r.connections_beyond_limit()}};
    out["connections"] = s.connections();
    out["buffered_bytes"] = s.buffered_bytes();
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
  std::printf(
      "            %llu keys not authorized; outcomes: %llu for leases not held, %llu invalid results\n",
      static_cast<unsigned long long>(r.refused_keys()),
      static_cast<unsigned long long>(r.outcomes_not_held()),
      static_cast<unsigned long long>(r.outcomes_invalid()));
  std::printf(
      "            connections: %u open, %llu KiB held unread; closed %llu silent, %llu holding too much, "
      "%llu beyond the limit\n",
      s.connections(), static_cast<unsigned long long>(s.buffered_bytes() >> 10),
      static_cast<unsigned long long>(r.silent_connections()),
      static_cast<unsigned long long>(r.hoarding_connections()),
      static_cast<unsigned long long>(r.connections_beyond_limit()));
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
  add_curve_client_options(cmd, args->curve);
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
