// `vivfarm run SPEC --db FILE --workers N`: a whole study on this machine in
// one command. Creates the study (or resumes it), starts one coordinator and
// N workers as child processes of this same program, shows progress, and
// ends with a summary and the Pareto front. No child outlives it: each is
// stopped by its pid, and each dies with its parent (PR_SET_PDEATHSIG).
#include <fcntl.h>
#include <spdlog/spdlog.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli/command_registry.hpp"
#include "cli/endpoint_check.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "cli/study_token.hpp"
#include "coordinator/status_client.hpp"
#include "launch/run_summary.hpp"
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

std::atomic<bool> g_interrupted{false};
void on_run_signal(int) { g_interrupted.store(true); }

constexpr auto kStartupBound = std::chrono::seconds(30);  // coordinator to be listening
constexpr auto kWorkerExitBound = std::chrono::seconds(10);
constexpr auto kTermBound = std::chrono::seconds(5);  // after SIGTERM, before SIGKILL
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
};

// One child process of this program.
struct Child {
  pid_t pid = -1;
  std::string role;  // "coordinator", "worker 2"
  bool running() const { return pid > 0; }
};

std::string self_exe() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("/proc/self/exe") : p.string();
}

// fork + exec of this program with `args`; stdout and stderr go to log_fd.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, int log_fd) {
  std::vector<std::string> argv_text;
  argv_text.push_back(exe);
  argv_text.insert(argv_text.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid != 0) return pid;
  // Child: only async-signal-safe calls until exec.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != parent) _exit(127);  // the parent died before prctl took effect
  if (log_fd >= 0) {
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
  }
  execv(exe.c_str(), argv.data());
  _exit(127);
}

// Non-blocking reap: true (and the exit code in *code) when the child has ended.
bool reaped(Child& child, int* code) {
  if (!child.running()) return true;
  int status = 0;
  const pid_t got = waitpid(child.pid, &status, WNOHANG);
  if (got != child.pid) return false;
  *code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  child.pid = -1;
  return true;
}

// Waits for the children together up to `bound` (cut short by an interrupt); then SIGTERM,
// and SIGKILL for any still there after kTermBound.
void stop_children(const std::vector<Child*>& children, std::chrono::seconds bound) {
  int code = 0;
  auto all_ended_by = [&](Clock::time_point deadline, bool interruptible) {
    for (;;) {
      bool all = true;
      for (Child* c : children) all = reaped(*c, &code) && all;
      if (all) return true;
      if (Clock::now() >= deadline || (interruptible && g_interrupted.load())) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  };
  if (all_ended_by(Clock::now() + bound, true)) return;
  for (Child* c : children)
    if (c->running()) kill(c->pid, SIGTERM);
  if (all_ended_by(Clock::now() + kTermBound, false)) return;
  for (Child* c : children) {
    if (!c->running()) continue;
    kill(c->pid, SIGKILL);
    waitpid(c->pid, nullptr, 0);
    c->pid = -1;
  }
}

// SIGTERM to the children at once, then stop_children's wait (and SIGKILL) for them.
void terminate_children(const std::vector<Child*>& children) {
  for (Child* c : children)
    if (c->running()) kill(c->pid, SIGTERM);
  stop_children(children, kTermBound);
}

// The last non-empty line of a log written after byte `from` (what a child of this run
// said before it stopped, not an earlier run's), or "".
std::string last_line(const fs::path& path, std::streamoff from) {
  std::ifstream in(path);
  in.seekg(from);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

// A double as text that reads back to the same value (std::to_string keeps 6 decimals:
// a limit of 1e-7 s became "0.000000", which means none).
std::string exact_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", v);
  return text;
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<study::CaseDef> case_definitions(const std::vector<storage::CaseRecord>& records) {
  std::vector<study::CaseDef> out;
  out.reserve(records.size());
  for (const storage::CaseRecord& r : records) out.push_back(r.definition);
  return out;
}

// Creates the study, or checks that an existing database holds this spec's study: the
// same study built again from the spec and the files it names (its text may differ in
// comments and layout).
int ensure_study(const RunArgs& a) {
  std::error_code ec;
  if (fs::exists(a.db, ec) && !a.force) {
    auto db = storage::StudyDb::open_read_only(a.db);
    if (!db) {
      std::cerr << "vivfarm run: " << db.error().message << "\n";
      return kExitBadInput;
    }
    auto definition = db->load_definition();
    auto cases =
        definition ? db->load_cases() : Expected<std::vector<storage::CaseRecord>>(definition.error());
    auto counts = cases ? db->state_counts() : Expected<storage::StateCounts>(cases.error());
    if (!counts) {
      std::cerr << "vivfarm run: " << counts.error().message << "\n";
      return kExitFailure;
    }
    const bool same_text = definition->spec_text == read_text(a.spec);
    auto rebuilt = study::create_study(a.spec, definition->seed);
    if (!rebuilt) {
      // The spec is the stored one and only files it names are gone (moved, cleaned up): the
      // stored study is complete without them. Any other failure is a file that changed.
      const auto missing = same_text ? study::missing_inputs(a.spec) : std::vector<fs::path>{};
      const auto changed = study::changed_inputs(a.spec, definition->deck_text, definition->current_text,
                                                 definition->current_kind);
      if (missing.empty() || !changed.empty()) {
        std::cerr << "vivfarm run: " << rebuilt.error().message
                  << (changed.empty()
                          ? ""
                          : " (" + changed.front().string() + " changed since the study was created)")
                  << "\n";
        return kExitBadInput;
      }
      spdlog::warn("{} is gone; resuming the study as stored in {}", missing.front().string(), a.db);
    } else if (const std::string differs =
                   study::study_difference(*definition, case_definitions(*cases), *rebuilt);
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
  auto study = study::create_study(a.spec);
  if (!study) {
    std::cerr << "vivfarm run: " << study.error().message << "\n";
    return kExitBadInput;
  }
  for (const auto& w : study->facts.deck_warnings) spdlog::warn("{}", w);
  auto db = storage::StudyDb::create(a.db, study->definition, study->cases, a.force);
  if (!db) {
    std::cerr << "vivfarm run: " << db.error().message << "\n";
    return kExitFailure;
  }
  std::printf("created study %s in %s: baseline + %zu designs, seed %llu\n", study->definition.name.c_str(),
              a.db.c_str(), study->cases.size() - 1, static_cast<unsigned long long>(study->definition.seed));
  return kExitOk;
}

void print_progress(const wire::StatusReply& s, bool tty) {
  const double total = static_cast<double>(std::max<std::uint64_t>(1, s.cases_total()));
  const double finished = static_cast<double>(s.done() + s.failed());
  constexpr int kBar = 24;
  const int filled = static_cast<int>(kBar * finished / total);
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kBar, '.');
  char eta[32];
  if (s.eta_s() >= 0 && s.workers_alive() > 0) {
    std::snprintf(eta, sizeof eta, "%.0f s", s.eta_s());
  } else {
    std::snprintf(eta, sizeof eta, "?");
  }
  std::fprintf(stderr, "%s[%s] %llu/%llu done, %llu failed, %llu running | %.1f/s | ETA %s | %u workers%s",
               tty ? "\r" : "", bar.c_str(), static_cast<unsigned long long>(s.done()),
               static_cast<unsigned long long>(s.cases_total()), static_cast<unsigned long long>(s.failed()),
               static_cast<unsigned long long>(s.running()), s.results_per_s(), eta, s.workers_alive(),
               tty ? "   " : "\n");
  std::fflush(stderr);
}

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
  std::printf(
      "Pareto front: %zu designs (J = |E_drag| J, |E_VIV| J, P2P1..3 m; then each in %% against the "
      "baseline)%s\n",
      summary->front.size(), summary->has_baseline ? "" : "; no baseline result");
  std::printf("  %6s %12s %12s %10s %10s %10s   %8s %8s %8s %8s %8s\n", "case", "|E_drag|", "|E_VIV|", "P2P1",
              "P2P2", "P2P3", "E_drag %", "E_VIV %", "P2P1 %", "P2P2 %", "P2P3 %");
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
  if (int made = ensure_study(a); made != kExitOk) return made;

  const int log_fd = open(a.log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  const std::streamoff log_start = log_fd >= 0 ? static_cast<std::streamoff>(lseek(log_fd, 0, SEEK_END)) : 0;
  if (log_fd < 0) {
    std::cerr << "vivfarm run: cannot open the log " << a.log << "\n";
    return kExitFailure;
  }
  const std::string exe = self_exe();
  const std::string endpoint_file = a.db + ".endpoint";
  std::error_code ec;
  fs::remove(endpoint_file, ec);
  std::signal(SIGINT, on_run_signal);
  std::signal(SIGTERM, on_run_signal);

  // Its own workers only: a fresh token (unless one is set) reaches the children through
  // their environment, never their command lines.
  if (const char* set = std::getenv(kTokenVariable); set == nullptr || *set == '\0')
    setenv(kTokenVariable, new_token().c_str(), 1);
  std::vector<std::string> coordinator_args{"coordinator",
                                            "--db",
                                            a.db,
                                            "--bind",
                                            a.bind,
                                            "--exit-when-done",
                                            "--endpoint-file",
                                            endpoint_file,
                                            "--case-wall-limit",
                                            exact_text(a.wall_limit_s)};
  Child coordinator{spawn(exe, coordinator_args, log_fd), "coordinator"};
  std::vector<Child> workers;
  auto worker_children = [&] {
    std::vector<Child*> out;
    for (Child& w : workers) out.push_back(&w);
    return out;
  };
  auto stop_all = [&] {
    std::vector<Child*> all = worker_children();
    all.push_back(&coordinator);
    terminate_children(all);
    close(log_fd);
    fs::remove(endpoint_file, ec);  // its coordinator is gone
  };

  // The coordinator writes its endpoint once it listens (tcp://...:* picks a port).
  std::string endpoint;
  const auto started = Clock::now();
  int code = 0;
  while (endpoint.empty()) {
    if (reaped(coordinator, &code)) {
      std::cerr << "vivfarm run: the coordinator exited (code " << code << ") before listening";
      if (const std::string why = last_line(a.log, log_start); !why.empty()) std::cerr << ": " << why;
      std::cerr << "; see " << a.log << "\n";
      stop_all();
      return kExitFailure;
    }
    if (g_interrupted.load() || Clock::now() - started > kStartupBound) {
      std::cerr << "vivfarm run: "
                << (g_interrupted ? "interrupted" : "the coordinator did not start listening") << "; see "
                << a.log << "\n";
      stop_all();
      return kExitFailure;
    }
    std::ifstream in(endpoint_file);
    std::getline(in, endpoint);
    if (endpoint.empty()) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::printf("coordinator on %s; %d workers x %d jobs; log in %s\n", endpoint.c_str(), a.workers, a.jobs,
              a.log.c_str());
  std::fflush(stdout);
  const std::vector<std::string> worker_args{
      "worker", "--connect", endpoint, "--jobs", std::to_string(a.jobs), "--until-done"};
  for (int i = 0; i < a.workers; ++i) {
    workers.push_back({spawn(exe, worker_args, log_fd), "worker " + std::to_string(i + 1)});
  }

  const bool tty = isatty(STDERR_FILENO) != 0;
  auto last_line = Clock::now() - std::chrono::hours(1);
  int restarts_left = 3 * a.workers;
  int coordinator_code = -1;
  int workers_told_done = 0;             // workers that left because the study is complete
  std::vector<Child*> exits_to_confirm;  // workers that exited 0, until the coordinator says why
  bool coordinator_stopped = false;
  const auto restart = [&](Child& w, int worker_code) {
    if (restarts_left > 0) {
      --restarts_left;
      std::fprintf(stderr, "\nvivfarm run: %s exited (code %d); starting another\n", w.role.c_str(),
                   worker_code);
      w.pid = spawn(exe, worker_args, log_fd);
    } else {
      std::fprintf(stderr, "\nvivfarm run: %s exited (code %d); no restarts left\n", w.role.c_str(),
                   worker_code);
    }
  };
  while (coordinator_code < 0) {
    // Every worker has heard the study is complete: the coordinator's
    // farewell time (for workers that might still come back) is not needed.
    if (workers_told_done == a.workers && !coordinator_stopped) {
      kill(coordinator.pid, SIGTERM);
      coordinator_stopped = true;
    }
    if (g_interrupted.load()) {
      std::cerr << "\nvivfarm run: interrupted; stopping the coordinator and the workers (the "
                   "study resumes with the same command)\n";
      stop_all();
      return kExitFailure;
    }
    if (reaped(coordinator, &code)) {
      coordinator_code = code;
      break;
    }
    for (Child& w : workers) {
      int worker_code = 0;
      if (!w.running() || !reaped(w, &worker_code)) continue;
      // Exit 0 is a worker told the study is complete, or one stopped by a signal from
      // outside (it also exits 0): the coordinator says which, below. Anything else died.
      if (worker_code == 0)
        exits_to_confirm.push_back(&w);
      else
        restart(w, worker_code);
    }
    if (!exits_to_confirm.empty()) {
      // Unanswered (a busy coordinator): asked again on the next pass.
      if (const auto s = coordinator::request_live_status(endpoint, std::chrono::milliseconds(1000)); s) {
        const bool complete = s->done() + s->failed() >= s->cases_total();
        for (Child* w : exits_to_confirm) {
          if (complete)
            ++workers_told_done;
          else
            restart(*w, 0);
        }
        exits_to_confirm.clear();
      }
    }
    // No worker left and none to start, while the study is not complete (no worker was told
    // so): the coordinator would wait for workers forever.
    const bool any_running =
        std::any_of(workers.begin(), workers.end(), [](const Child& w) { return w.running(); });
    if (!any_running && workers_told_done == 0 && exits_to_confirm.empty()) {
      std::cerr << "\nvivfarm run: every worker died and the " << 3 * a.workers
                << " restarts are used up (see " << a.log
                << ": workers that die on every case, out of memory for one, use them up); stopping. "
                   "The same command resumes.\n";
      stop_all();
      return kExitFailure;
    }
    if (auto s = coordinator::request_live_status(endpoint, std::chrono::milliseconds(500)); s) {
      if (tty || Clock::now() - last_line > std::chrono::seconds(5)) {
        print_progress(*s, tty);
        last_line = Clock::now();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  }
  // The last progress line can be a moment old; the summary below has the
  // final counts, so on a terminal the line is cleared rather than left.
  if (tty) std::fprintf(stderr, "\r\033[K");
  // Workers leave by themselves once told the study is complete; after a coordinator that
  // failed they would wait for it, so they are stopped at once.
  if (coordinator_code != 0)
    terminate_children(worker_children());
  else
    stop_children(worker_children(), kWorkerExitBound);
  close(log_fd);
  fs::remove(endpoint_file, ec);  // its coordinator is gone
  if (coordinator_code != 0) {
    std::cerr << "vivfarm run: the coordinator failed (exit code " << coordinator_code << "); see " << a.log
              << ". Run the same command again to resume.\n";
    return kExitFailure;
  }
  return print_summary(a);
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
