// `vivfarm case series --db STUDY.db ID -o FILE.csv`: one stored case run again as the study
// ran it, its time series written as one tidy CSV (docs/report.md, "A case's time series").
// Opens the study read-only.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/number_checks.hpp"
#include "cli/output_guard.hpp"
#include "report/case_rerun.hpp"
#include "report/series_csv.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::cli {
namespace {

struct CaseSeriesArgs {
  std::string db;
  std::int64_t id = 0;
  std::string output;
};

int run_case_series(const CaseSeriesArgs& a) {
  if (const std::string why = overwrites_input("-o", a.output, database_files(a.db)); !why.empty()) {
    std::cerr << "vivfarm case series: " << why << "\n";
    return kExitBadInput;
  }
  auto db = storage::StudyDb::open_read_only(a.db);
  if (!db) {
    std::cerr << "vivfarm case series: " << db.error().message << "\n";
    return kExitBadInput;
  }
  auto def = db->load_definition();
  if (!def) {
    std::cerr << "vivfarm case series: " << def.error().message << "\n";
    return kExitFailure;
  }
  auto record = db->load_case(a.id);
  if (!record) {
    std::cerr << "vivfarm case series: " << a.db << ": " << record.error().message << "\n";
    return kExitBadInput;
  }
  std::optional<storage::CaseResult> stored;
  if (auto results = db->load_results())
    for (const auto& r : *results)
      if (r.case_id == a.id) stored = r;

  const bool tty = isatty(STDERR_FILENO) != 0;
  double next = 0;
  const double t_end = def->settings.t_end;
  auto rerun = report::rerun_case(*def, record->definition, stored, [&](double t) {
    if (tty && t >= next) {
      std::fprintf(stderr, "\r  case %lld: t = %6.2f / %.3g s", static_cast<long long>(a.id), t, t_end);
      next = t + t_end / 50;
    }
    return true;
  });
  if (tty) std::fprintf(stderr, "\n");
  if (!rerun) {
    std::cerr << "vivfarm case series: " << rerun.error().message << "\n";
    return kExitBadInput;
  }
  const report::SeriesIds ids{a.id, record->definition.design_id, record->definition.scenario};
  if (a.output == "-") {
    report::write_series_csv(rerun->series, ids, std::cout);
    std::cout.flush();
    if (!std::cout) return kExitFailure;
  } else {
    const std::string tmp = a.output + ".tmp." + std::to_string(::getpid());
    std::int64_t rows = 0;
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      rows = report::write_series_csv(rerun->series, ids, out);
      out.flush();
      if (!out) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        std::cerr << "vivfarm case series: cannot write " << a.output << "\n";
        return kExitFailure;
      }
    }
    std::error_code ec;
    std::filesystem::rename(tmp, a.output, ec);
    if (ec) {
      std::cerr << "vivfarm case series: cannot move " << tmp << " to " << a.output << ": " << ec.message()
                << "\n";
      std::filesystem::remove(tmp, ec);
      return kExitFailure;
    }
    std::fprintf(stderr, "wrote %lld rows to %s\n", static_cast<long long>(rows), a.output.c_str());
  }
  const run::RunResult& r = rerun->result;
  if (r.status == run::RunStatus::Diverged) {
    std::fprintf(stderr,
                 "vivfarm case series: case %lld diverged at t = %.6g s (%s); the series stop there\n",
                 static_cast<long long>(a.id), r.t_diverged, r.reason.c_str());
    return kExitDiverged;
  }
  if (stored && !rerun->matches_stored)
    std::fprintf(
        stderr,
        "vivfarm case series: warning: case %lld run again does not give its recorded result bit for "
        "bit (another build or machine?)\n",
        static_cast<long long>(a.id));
  return kExitOk;
}

// After `case` (order 25) has made its group.
const RegisterCommand reg(26, "case series", [](CLI::App& app, int& exit_code) {
  auto* group = app.get_subcommand("case");
  auto args = std::make_shared<CaseSeriesArgs>();
  auto* cmd = group->add_subcommand(
      "series", "Run one case again as the study ran it and write its time series as one tidy CSV");
  cmd->add_option("--db", args->db, "study database file (read only)")->required()->check(CLI::ExistingFile);
  cmd->add_option("id", args->id, "case id (0 is the baseline)")->required()->transform(case_id_number());
  cmd->add_option("-o,--output", args->output, "CSV file to write (replaced whole), or - for stdout")
      ->required()
      ->check(non_empty("a CSV file name or -"));
  cmd->footer(
      "Columns: case_id, design_id, scenario (blank in a plain study), t_s, E_VIV_J, E_drag_J (cumulative), "
      "P_VIV_W, P_drag_W, y_z<depth>_m at each sensor, s_rel_<slider>_m of each BNES slider; a row every "
      "output step of the deck (dtOut). pandas: pd.read_csv(FILE).\n"
      "Exit codes: 0 ok, 1 the CSV cannot be written, 2 bad input (not a study database, no such case), 3 "
      "the run diverged (the rows up to then are written).");
  cmd->callback([args, &exit_code] { exit_code = run_case_series(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
