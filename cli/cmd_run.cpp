// `vivfarm run SPEC --db FILE --workers N`: a whole study on this machine in
// one command. Creates the study (or resumes it), runs it on a local farm (one
// coordinator and N workers, child processes of this same program, supervised
// by launch/local_farm.hpp), shows progress, and ends with a summary and the
// Pareto front. This file holds the options, the checks of the arguments and
// of the study, and what is printed.
#include <spdlog/spdlog.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli/command_registry.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/live_page_option.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "cli/study_token.hpp"
#include "launch/child_process.hpp"
#include "launch/local_farm.hpp"
#include "launch/run_summary.hpp"
#include "launch/stop_signals.hpp"
#include "proto/curve_keys.hpp"
#include "proto/protocol.hpp"
#include "solver/deck/deck_override.hpp"
#include "storage/study_db.hpp"
#include "study/case_json.hpp"
#include "study/study_builder.hpp"
#include "study/study_compare.hpp"

namespace vivfarm::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr std::size_t kFrontRowsShown = 40;

struct RunArgs {
  std::string spec;
  std::string db;
  int workers = 2;
  int jobs = 1;
  std::string bind = "tcp://127.0.0.1:*";
  std::string log;
  bool force = false;
  double wall_limit_s = proto::kDefaultCaseWallLimitS;
  std::string http;  // the coordinator's live page, [ADDR:]PORT
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// A private folder (0700) of this run's CURVE keys: the coordinator's pair and one pair its
// workers and status requests share, removed when the run ends.
class RunKeys {
 public:
  static Expected<RunKeys> make() {
    std::string pattern = (fs::temp_directory_path() / "vivfarm-keys-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) return Error{"cannot make a private folder for the run's keys"};
    RunKeys keys;
    keys.dir_ = pattern;
    for (const char* name : {"coordinator", "worker"}) {
      auto pair = proto::new_curve_key_pair();
      if (!pair) return pair.error();
      if (Status written = proto::write_curve_key_files((fs::path(keys.dir_) / name).string(), *pair, false);
          !written)
        return written.error();
    }
    std::error_code ec;
    fs::copy_file(fs::path(keys.dir_) / "worker.pub", fs::path(keys.dir_) / "authorized_keys", ec);
    if (ec) return Error{"cannot write the run's authorized keys: " + ec.message()};
    return keys;
  }
  RunKeys(RunKeys&& other) noexcept : dir_(std::exchange(other.dir_, std::string())) {}
  RunKeys& operator=(RunKeys&&) = delete;
  RunKeys(const RunKeys&) = delete;
  ~RunKeys() {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }
  void hand_to(launch::FarmPlan& plan) const {
    const fs::path d(dir_);
    plan.coordinator_key = (d / "coordinator.key").string();
    plan.coordinator_pub = (d / "coordinator.pub").string();
    plan.client_key = (d / "worker.key").string();
    plan.authorized_keys = (d / "authorized_keys").string();
  }

 private:
  RunKeys() = default;
  std::string dir_;
};

// Creates the study, or checks that an existing database holds this spec's study: the
// same study built again from the spec and the files it names (its text may differ in
// comments and layout).
int ensure_study(const RunArgs& a) {
  std::error_code ec;
  if (fs::exists(a.db, ec) && !a.force) {
    auto db = storage::StudyDb::open_read_only(a.db);
    if (!db) {
      std::cerr << "vivfarm run: " << db.error().message << "\n";
      return exit_for_open(db.error());
    }
    auto definition = db->load_definition();
    auto counts = definition ? db->state_counts() : Expected<storage::StateCounts>(definition.error());
    if (!counts) {
      std::cerr << "vivfarm run: " << counts.error().message << "\n";
      return kExitFailure;
    }
    const bool same_text = definition->spec_text == read_text(a.spec);
    // The stored study and the rebuilt one are compared a page of each at a time, so that a
    // study of 10^6 cases is checked in the memory of one page (docs/storage.md).
    auto rebuilt = study::plan_study(a.spec, definition->seed);
    bool db_failed = false;
    Expected<bool> same_cases = rebuilt ? Expected<bool>(false) : Expected<bool>(rebuilt.error());
    if (rebuilt) {
      std::int64_t after = -1;
      const study::StoredCasePages stored = [&]() -> Expected<std::vector<study::CaseDef>> {
        auto page = db->load_all_cases_page(after, study::kCasePiece, *definition);
        if (!page) {
          db_failed = true;
          return page.error();
        }
        std::vector<study::CaseDef> out;
        out.reserve(page->size());
        for (storage::CaseRecord& r : *page) out.push_back(std::move(r.definition));
        if (!out.empty()) after = out.back().id;
        return out;
      };
      same_cases = study::same_first_round(stored, rebuilt->cases);
    }
    if (db_failed) {
      std::cerr << "vivfarm run: " << same_cases.error().message << "\n";
      return kExitFailure;
    }
    if (!same_cases) {
      // The spec is the stored one and only files it names are gone (moved, cleaned up): the
      // stored study is complete without them. Any other failure is a file that changed.
      const auto missing = same_text ? study::missing_inputs(a.spec) : std::vector<fs::path>{};
      const auto changed = study::changed_inputs(a.spec, definition->deck_text, definition->current_text,
                                                 definition->current_kind);
      if (missing.empty() || !changed.empty()) {
        std::cerr << "vivfarm run: " << same_cases.error().message
                  << (changed.empty()
                          ? ""
                          : " (" + changed.front().string() + " changed since the study was created)")
                  << "\n";
        return kExitBadInput;
      }
      spdlog::warn("{} is gone; resuming the study as stored in {}", missing.front().string(), a.db);
    } else if (const std::string differs =
                   study::study_difference(*definition, rebuilt->definition, *same_cases);
               !differs.empty()) {
      const std::int64_t finished = counts->done + counts->failed;
      std::cerr << "vivfarm run: " << a.db << " holds another study (created from " << definition->spec_name
                << "): " << differs << " of " << a.spec
                << (same_text && (definition->deck_text != rebuilt->definition.deck_text ||
                                  definition->current_text != rebuilt->definition.current_text)
                        ? " (the files it names changed)"
                        : "")
                << " differ from it; use another --db, or --force to replace it and lose its " << finished
                << " finished cases\n";
      return kExitBadInput;
    }
    std::printf(
        "resuming the study in %s%s\n", a.db.c_str(),
        same_text ? "" : " (the spec's text differs from the stored one; the study it defines does not)");
    return kExitOk;
  }
  auto study = study::plan_study(a.spec);
  if (!study) {
    std::cerr << "vivfarm run: " << study.error().message << "\n";
    return kExitBadInput;
  }
  for (const auto& w : study->facts.deck_warnings) spdlog::warn("{}", w);
  const std::int64_t total = study->cases.total();
  bool spec_failed = false;  // a case the spec cannot make, found while the cases are written
  auto db = storage::StudyDb::create(
      a.db, study->definition,
      [&]() -> Expected<std::vector<study::CaseDef>> {
        auto piece = study->cases.next(study::kCasePiece);
        spec_failed = !piece;
        return piece;
      },
      a.force);
  if (!db) {
    std::cerr << "vivfarm run: " << db.error().message << "\n";
    return spec_failed ? kExitBadInput : kExitFailure;
  }
  std::printf("created study %s in %s: baseline + %lld designs, seed %llu\n", study->definition.name.c_str(),
              a.db.c_str(), static_cast<long long>(total - 1),
              static_cast<unsigned long long>(study->definition.seed));
  return kExitOk;
}

void print_progress(const launch::FarmProgress& s, bool tty) {
  const double total = static_cast<double>(std::max<std::uint64_t>(1, s.cases_total));
  const double finished = static_cast<double>(s.done + s.failed);
  constexpr int kBar = 24;
  const int filled = static_cast<int>(kBar * finished / total);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kBar, '.');
  char eta[32];
  if (s.eta_s >= 0 && s.workers_alive > 0) {
    std::snprintf(eta, sizeof eta, "%.0f s", s.eta_s);
  } else {
    std::snprintf(eta, sizeof eta, "?");
  }
  std::fprintf(stderr, "%s[%s] %llu/%llu done, %llu failed, %llu running | %.1f/s | ETA %s | %u workers%s",
               tty ? "\r" : "", bar.c_str(), static_cast<unsigned long long>(s.done),
               static_cast<unsigned long long>(s.cases_total), static_cast<unsigned long long>(s.failed),
               static_cast<unsigned long long>(s.running), s.results_per_s, eta, s.workers_alive,
               tty ? "   " : "\n");
  std::fflush(stderr);
}

// What the farm says while it runs: the coordinator's endpoint on stdout; workers that
// exit, and progress, on stderr (on a terminal one line redrawn in place, else a line
// every 5 s).
class RunProgress final : public launch::FarmObserver {
 public:
  explicit RunProgress(const RunArgs& a) : a_(a), tty_(isatty(STDERR_FILENO) != 0) {}
  bool tty() const { return tty_; }

  void listening(const std::string& endpoint) override {
    std::printf("coordinator on %s; %d workers x %d jobs; log in %s\n", endpoint.c_str(), a_.workers, a_.jobs,
                a_.log.c_str());
    const char* token = std::getenv(kTokenVariable);
    if (const std::string page =
            a_.http.empty() ? "" : live_page_line(launch::http_url_file_of(a_.db), token ? token : "");
        !page.empty())
      std::printf("%s\n", page.c_str());
    std::fflush(stdout);
  }
  void worker_exited(int worker, int code, bool replaced) override {
    std::fprintf(stderr, "\nvivfarm run: worker %d exited (code %d); %s\n", worker, code,
                 replaced ? "starting another" : "no restarts left");
  }
  void progress(const launch::FarmProgress& p) override {
    if (tty_ || Clock::now() - last_line_ > std::chrono::seconds(5)) {
      print_progress(p, tty_);
      last_line_ = Clock::now();
    }
  }

 private:
  const RunArgs& a_;
  const bool tty_;
  Clock::time_point last_line_ = Clock::now() - std::chrono::hours(1);
};

// The selected design, and how far the next front member lies behind it: the choice between
// designs a few % apart is not resolved by one chaotic run each (README, "chaotic").
void print_selection(const launch::SelectionGap& s, const std::string& db) {
  std::printf("selected design (* above): case %lld", static_cast<long long>(s.selected));
  if (!s.compared) {
    std::printf("\n");
    return;
  }
  std::printf(", its objectives over the baseline's of norm %.5g; next case %lld at %.5g", s.norm,
              static_cast<long long>(s.next_id), s.next_norm);
  if (!s.gap_percent) {  // a member with J = 0: no relative gap to give
    std::printf("\n");
    return;
  }
  const double gap = *s.gap_percent;
  std::printf(gap < 1000 ? " (%.3g %% further)\n" : " (%.0f %% further)\n", gap);
  if (!s.resolved())
    std::printf(
        "  with BNES a 1e-4 change of the current moves a design's objectives by a few %%, so this choice "
        "is\n"
        "  not resolved: compare both under perturbed currents (vivfarm simulate --db %s --case ID --current "
        "FILE)\n",
        db.c_str());
}

// A robust study's choice: the selected design's change against the baseline per objective,
// with its interval, whether the selection is resolved, and the designs it could not be
// told from (docs/robust-studies.md).
void print_robust_choice(const results::RobustSummary& r, const std::vector<std::string>& names) {
  if (r.races)
    std::printf("race: %lld rounds, %lld of %lld designs left, %lld scenarios each, %lld runs in all; %s\n",
                static_cast<long long>(r.round + 1), static_cast<long long>(r.designs_in_race),
                static_cast<long long>(r.designs), static_cast<long long>(r.scenarios_per_design),
                static_cast<long long>(r.runs_planned),
                r.ending ? results::to_string(*r.ending) : "not ended");
  if (!r.selected) {
    std::printf("selected design: none yet\n");
    return;
  }
  std::printf(
      "selected design (* above): %lld, norm %.4g +- %.2g; against the baseline under the same scenarios,\n",
      static_cast<long long>(*r.selected), r.norm, r.norm_se);
  for (std::size_t k = 0; k < r.change.size() && k < names.size(); ++k)
    std::printf("  %-11s %+7.2f %%  [%+7.2f, %+7.2f] at %.0f %%\n", names[k].c_str(), r.change[k].pct,
                r.change[k].low, r.change[k].high, r.confidence * 100);
  if (r.races) {
    std::printf("the selection is %s (probability it is the best %.2f)",
                r.resolved ? "resolved" : "NOT resolved", r.p_best);
    if (r.indistinguishable.empty()) {
      std::printf("\n");
    } else {
      std::printf("; it cannot be told from design%s", r.indistinguishable.size() == 1 ? "" : "s");
      for (std::size_t k = 0; k < r.indistinguishable.size() && k < 10; ++k)
        std::printf("%s %lld", k ? "," : "", static_cast<long long>(r.indistinguishable[k]));
      std::printf("%s\n", r.indistinguishable.size() > 10 ? ", ..." : "");
    }
  } else if (r.runner_up) {
    std::printf("next: design %lld at norm %.4g\n", static_cast<long long>(*r.runner_up), r.runner_up_norm);
  }
}

int print_summary(const RunArgs& a) {
  const auto summary = launch::summarize_study(a.db);
  if (!summary) {
    std::cerr << "vivfarm run: " << summary.error().message << "\n";
    return kExitFailure;
  }
  const storage::StateCounts& counts = summary->counts;
  std::printf("\nstudy %s: %lld cases, %lld done, %lld failed, %lld not run\n", a.db.c_str(),
              static_cast<long long>(counts.total()), static_cast<long long>(counts.done),
              static_cast<long long>(counts.failed), static_cast<long long>(counts.pending + counts.leased));
  for (const launch::FailedCase& c : summary->failures) {
    std::printf("  case %lld failed (%s): %s\n", static_cast<long long>(c.case_id), c.kind.c_str(),
                c.message.c_str());
  }
  const std::size_t sensors = summary->objective_names.size() > 2 ? summary->objective_names.size() - 2 : 0;
  std::printf(
      "Pareto front: %zu designs (J = |E_drag| J, |E_VIV| J, P2P1..%zu m%s; then each in %% against the "
      "baseline)%s\n",
      summary->front.size(), sensors, summary->robust ? ", each its aggregate over its scenarios" : "",
      summary->has_baseline ? "" : "; no baseline result");
  std::printf("  %6s %12s %12s", summary->robust ? "design" : "case", "|E_drag|", "|E_VIV|");
  for (std::size_t k = 1; k <= sensors; ++k) std::printf(" %10s", ("P2P" + std::to_string(k)).c_str());
  std::printf("   %8s %8s", "E_drag %", "E_VIV %");
  for (std::size_t k = 1; k <= sensors; ++k) std::printf(" %8s", ("P2P" + std::to_string(k) + " %").c_str());
  std::printf("\n");
  std::size_t shown = 0;
  for (const launch::FrontRow& row : summary->front) {
    if (shown++ == kFrontRowsShown) {
      std::printf("  ... %zu more: vivfarm export pareto --db %s -o front.csv\n",
                  summary->front.size() - kFrontRowsShown, a.db.c_str());
      break;
    }
    std::printf("%s %6lld", row.selected ? " *" : "  ", static_cast<long long>(row.case_id));
    for (std::size_t k = 0; k < row.objectives.size(); ++k) {
      std::printf(k < 2 ? " %12.6g" : " %10.4g", row.objectives[k]);
    }
    for (const double d : row.percent) std::printf(" %8.2f", d);
    std::printf("\n");
  }
  if (summary->selection) print_selection(*summary->selection, a.db);
  if (summary->robust) print_robust_choice(*summary->robust, summary->objective_names);
  std::printf("export: vivfarm export pareto --db %s -o front.csv\n", a.db.c_str());
  if (!summary->complete()) return kExitFailure;
  // Complete, but nothing to compare: say so on stderr and in the exit code.
  if (!summary->comparable()) {
    std::fflush(stdout);
    std::cerr << "vivfarm run: the study is complete but "
              << (summary->baseline_failed ? "its baseline failed, so no design can be measured against it"
                                           : "no design case succeeded")
              << "; the failures are listed above\n";
    return kExitFailure;
  }
  return kExitOk;
}

// Says how the farm ended and gives the exit code: for a study served to its end, the
// summary's.
int report_end(const launch::FarmOutcome& farm, const RunArgs& a, bool tty) {
  switch (farm.end) {
    case launch::FarmEnd::coordinator_quit_early:
      std::cerr << "vivfarm run: the coordinator exited (code " << farm.coordinator_code
                << ") before listening";
      if (!farm.last_log_line.empty()) std::cerr << ": " << farm.last_log_line;
      std::cerr << "; see " << a.log << "\n";
      return kExitFailure;
    case launch::FarmEnd::coordinator_not_listening:
      std::cerr << "vivfarm run: the coordinator did not start listening; see " << a.log << "\n";
      return kExitFailure;
    case launch::FarmEnd::interrupted:
      if (!farm.listened) {
        std::cerr << "vivfarm run: interrupted; see " << a.log << "\n";
      } else {
        std::cerr
            << "\nvivfarm run: interrupted; stopping the coordinator and the workers (the study resumes "
               "with the same command)\n";
      }
      return kExitFailure;
    case launch::FarmEnd::workers_used_up:
      std::cerr << "\nvivfarm run: every worker died and the " << farm.restart_limit
                << " restarts are used up (see " << a.log
                << ": workers that die on every case, out of memory for one, use them up); stopping. "
                   "The same command resumes.\n";
      return kExitFailure;
    case launch::FarmEnd::coordinator_failed:
    case launch::FarmEnd::coordinator_done:
      break;
  }
  // The last progress line can be a moment old; the summary below has the final counts,
  // so on a terminal the line is cleared rather than left.
  if (tty) std::fprintf(stderr, "\r\033[K");
  if (farm.end == launch::FarmEnd::coordinator_failed) {
    std::cerr << "vivfarm run: the coordinator failed (exit code " << farm.coordinator_code << "); see "
              << a.log << ". Run the same command again to resume.\n";
    return kExitFailure;
  }
  return print_summary(a);
}

int run_study(const RunArgs& a_in) {
  RunArgs a = a_in;
  if (a.log.empty()) a.log = a.db + ".log";
  if (auto token = study_token(""); !token) {  // a VIVFARM_TOKEN of blanks would let any worker in
    std::cerr << "vivfarm run: " << token.error().message << "\n";
    return kExitBadInput;
  }
  const auto inputs = spec_files(a.spec, study::spec_input_files(a.spec));
  auto log_inputs = database_files(a.db);
  log_inputs.insert(log_inputs.end(), inputs.begin(), inputs.end());
  for (const std::string& why :
       {overwrites_input("--log", a.log, log_inputs), overwrites_input("--db", a.db, inputs)}) {
    if (why.empty()) continue;
    std::cerr << "vivfarm run: " << why << "\n";
    return kExitBadInput;
  }
  if (auto page = web::parse_http_address(a.http); !a.http.empty() && !page) {
    std::cerr << "vivfarm run: " << page.error().message << "\n";
    return kExitBadInput;
  }
  if (int made = ensure_study(a); made != kExitOk) return made;

  // Its own workers only: a fresh token (unless one is set) reaches the children through
  // their environment, never their command lines.
  if (const char* set = std::getenv(kTokenVariable); set == nullptr || *set == '\0')
    setenv(kTokenVariable, new_token().c_str(), 1);
  launch::FarmPlan plan;
  plan.program = launch::current_program();
  plan.db = a.db;
  plan.log = a.log;
  plan.workers = a.workers;
  plan.jobs = a.jobs;
  plan.bind = a.bind;
  plan.case_wall_limit_s = a.wall_limit_s;
  plan.http = a.http;
  // Its coordinator admits its own workers only, over CURVE (docs/protocol.md, "Keys").
  std::optional<RunKeys> keys;
  if (proto::curve_available()) {
    auto made = RunKeys::make();
    if (!made) {
      std::cerr << "vivfarm run: " << made.error().message << "\n";
      return kExitFailure;
    }
    keys.emplace(std::move(*made));
    keys->hand_to(plan);
  } else {
    spdlog::warn("this libzmq has no CURVE: the farm talks in clear text on {}", a.bind);
  }
  const launch::StopSignals signals;  // Ctrl-C stops every child first
  RunProgress progress(a);
  const auto farm = launch::run_local_farm(plan, progress, signals.requested());
  if (!farm) {
    std::cerr << "vivfarm run: " << farm.error().message << "\n";
    return kExitFailure;
  }
  return report_end(*farm, a, progress.tty());
}

const RegisterCommand reg(70, "run", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand(
      "run", "Run a whole study here: create or resume it, start a coordinator and N workers");
  cmd->add_option("spec", args->spec, "study spec file (TOML; docs/study-spec.md)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--db", args->db,
                  "study database; created from SPEC if missing, resumed if it holds the study SPEC builds "
                  "(its deck, current, settings and cases; comments may differ)")
      ->required()
      ->check(file_name("a database file name"));
  cmd->add_option("--workers", args->workers, "worker processes to start")
      ->capture_default_str()
      ->transform(whole_number(1, 1024, "a whole number from 1 to 1024"));
  cmd->add_option("--jobs", args->jobs, "solver threads per worker")
      ->capture_default_str()
      ->transform(whole_number(1, 1024, "a whole number from 1 to 1024"));
  cmd->add_option("--bind", args->bind, "coordinator endpoint (tcp://127.0.0.1:* = any free port)")
      ->capture_default_str()
      ->check(zmq_endpoint(true));
  cmd->add_option("--log", args->log, "where the children's logs go (default: DB.log)")
      ->check(file_name("a log file name"));
  cmd->add_option("--case-wall-limit", args->wall_limit_s,
                  "s of wall time per case before it counts as timed out; 0 = none")
      ->capture_default_str()
      ->check(wall_limit_number());
  cmd->add_option("--http", args->http,
                  "the coordinator's live page at [ADDRESS:]PORT (PORT alone: 127.0.0.1; 0: any free port); "
                  "its address, with the run's token, is printed once it listens (docs/live-page.md)")
      ->type_name("[ADDR:]PORT");
  cmd->add_flag("--force", args->force, "replace an existing database (its results are lost)");
  cmd->footer(
      "Progress goes to stderr; the summary and the Pareto front (selected design marked *)\n"
      "to stdout. Interrupting (Ctrl-C) stops every child; the same command resumes.\n"
      "Exit codes: 0 the study is complete, with its baseline and at least one design done;\n"
      "1 runtime failure (coordinator failed, interrupted, database) or a complete study whose\n"
      "baseline or every design failed; 2 bad input (spec, deck, or --db holding another\n"
      "study). docs/protocol.md.");
  cmd->callback([args, &exit_code] { exit_code = run_study(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
