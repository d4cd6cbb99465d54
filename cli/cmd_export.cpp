// `vivfarm export pareto|results --db FILE -o FILE.csv`: a study's front or
// all its outcomes as CSV. Opens the study read-only, so it runs beside a
// coordinator that is writing.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <system_error>

#include "base/text_file.hpp"
#include "cli/command_registry.hpp"
#include "cli/output_guard.hpp"
#include "results/csv_export.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::cli {
namespace {

struct ExportArgs {
  std::string db;
  std::string output;
  results::ExportOptions options;
};

int run_export(results::ExportKind kind, const ExportArgs& a) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(a.db, ec)) {
    std::cerr << "vivfarm export: study database " << a.db << ": " << not_a_file(a.db) << "\n";
    return kExitBadInput;
  }
  if (const std::string why = overwrites_input("-o", a.output, database_files(a.db)); !why.empty()) {
    std::cerr << "vivfarm export: " << why << "\n";
    return kExitBadInput;
  }
  if (a.output == "-") {
    auto db = storage::StudyDb::open_read_only(a.db);
    if (!db) {
      std::cerr << "vivfarm export: " << db.error().message << "\n";
      return exit_for_open(db.error());
    }
    auto snapshot = db->load_snapshot();
    if (!snapshot) {
      std::cerr << "vivfarm export: " << snapshot.error().message << "\n";
      return kExitFailure;
    }
    results::write_export_csv(*snapshot, kind, std::cout, a.options);
    std::cout.flush();
    return std::cout ? kExitOk : kExitFailure;
  }
  if (std::filesystem::is_directory(a.output, ec)) {
    std::cerr << "vivfarm export: " << a.output << " is a folder; give a file name for the CSV\n";
    return kExitBadInput;
  }
  // Bad study files are bad input; anything after a successful open is a runtime failure.
  if (auto probe = storage::StudyDb::open_read_only(a.db); !probe) {
    std::cerr << "vivfarm export: " << probe.error().message << "\n";
    return exit_for_open(probe.error());
  }
  auto rows = results::export_csv_file(a.db, kind, a.output, a.options);
  if (!rows) {
    std::cerr << "vivfarm export: " << rows.error().message << "\n";
    return kExitFailure;
  }
  std::cout << "wrote " << *rows << (*rows == 1 ? " row" : " rows") << " to " << a.output << "\n";
  return kExitOk;
}

void add_kind(CLI::App& parent, const char* name, const char* description, results::ExportKind kind,
              int& exit_code) {
  auto args = std::make_shared<ExportArgs>();
  auto* cmd = parent.add_subcommand(name, description);
  cmd->add_option("--db", args->db, "study database (SQLite file made by `vivfarm study create`)")
      ->required()
      ->check(file_name("a study database"));
  cmd->add_option("-o,--output", args->output, "CSV file to write (replaced whole), or - for stdout")
      ->required()
      ->check(file_name("a CSV file name or -"));
  cmd->add_flag(
      "--deck-fields", args->options.deck_fields,
      "also a column per deck field the cases set, named by its path (line_type.bungee1.BA, ...): the "
      "fixed, variable, derived and mass-matched values each case's deck was given");
  cmd->callback([args, kind, &exit_code] { exit_code = run_export(kind, *args); });
}

const RegisterCommand reg(60, "export", [](CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "export",
      "Write a study's Pareto front, all its results or all its runs as CSV (safe while a coordinator runs)");
  cmd->require_subcommand(1);
  cmd->footer(
      "Columns: case_id, the design variables, E_VIV_J, E_drag_J, P2P1_m..P2P3_m, and\n"
      "d_<objective>_pct = (K - K_baseline) / |K_baseline| * 100 for J = |E_drag|, |E_VIV|,\n"
      "P2P1..3, then selected (1 for the design nearest the baseline-scaled origin).\n"
      "`results` adds is_baseline, status, failure columns, on_front and solver statistics.\n"
      "In a study with [scenarios], pareto and results have one row per design: for each\n"
      "objective its aggregate over the design's scenarios with _sd and _se, d_ against the\n"
      "baseline's aggregate over the same scenarios, scenarios (the count), norm and norm_se;\n"
      "`cases` has one row per run (docs/robust-studies.md).\n"
      "--deck-fields adds, after the variables, the value of each deck field the cases set.\n"
      "Exit codes: 0 ok, 1 runtime failure (writing the CSV), 2 bad input (missing or\n"
      "unreadable study database, bad arguments). See docs/storage.md.");
  add_kind(*cmd, "pareto", "The Pareto front: one row per non-dominated design, by case id",
           results::ExportKind::pareto, exit_code);
  add_kind(*cmd, "results",
           "Every case with an outcome (done or failed), by case id; in a study with scenarios, every "
           "design with its aggregate objectives",
           results::ExportKind::results, exit_code);
  add_kind(*cmd, "cases",
           "One row per run with an outcome: its design, scenario, current, raw metrics and solver "
           "statistics",
           results::ExportKind::cases, exit_code);
});

}  // namespace
}  // namespace vivfarm::cli
