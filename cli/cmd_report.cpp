// `vivfarm report --db STUDY.db -o DIR`: the study's results drawn as the paper draws them,
// as one offline HTML page and every figure as SVG and PNG (docs/report.md). Opens the
// study read-only: safe beside a running coordinator, and it never writes the database.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "cli/command_registry.hpp"
#include "cli/output_guard.hpp"
#include "report/report.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::cli {
namespace {

struct ReportArgs {
  std::string db;
  std::string out_dir;
  double png_scale = 2;
};

// The re-runs' progress on stderr: a bar redrawn in place on a terminal, otherwise a line
// at every quarter.
class ProgressBar {
 public:
  void show(const report::RerunProgress& p) {
    double t = 0, t_end = 0;
    for (std::size_t k = 0; k < p.t.size(); ++k) {
      t += p.t[k];
      t_end += p.t_end[k];
    }
    const double f = t_end > 0 ? std::min(1.0, t / t_end) : 1.0;
    if (tty_) {
      constexpr int kWidth = 30;
      const int filled = static_cast<int>(f * kWidth);
      std::string line = "\rre-running [" + std::string(static_cast<std::size_t>(filled), '#') +
                         std::string(static_cast<std::size_t>(kWidth - filled), '-') + "] ";
      char pct[16];
      std::snprintf(pct, sizeof pct, "%3.0f %%", 100 * f);
      line += pct;
      for (std::size_t k = 0; k < p.labels.size(); ++k) {
        char part[96];
        std::snprintf(part, sizeof part, "  %s %.2f/%.3g s", p.labels[k].c_str(), p.t[k], p.t_end[k]);
        line += part;
      }
      std::fputs(line.c_str(), stderr);
      if (f >= 1) std::fputs("\n", stderr);
      std::fflush(stderr);
      return;
    }
    const int quarter = static_cast<int>(std::floor(f * 4 + 1e-9));
    if (quarter <= last_quarter_) return;
    last_quarter_ = quarter;
    std::string names;
    for (const auto& l : p.labels) names += (names.empty() ? "" : " and ") + l;
    std::fprintf(stderr, "re-running %s: %d %%\n", names.c_str(), quarter * 25);
  }

 private:
  bool tty_ = isatty(STDERR_FILENO) != 0;
  int last_quarter_ = -1;
};

int run_report(const ReportArgs& a) {
  for (const std::string& name : report::report_file_names()) {
    const std::string out = (std::filesystem::path(a.out_dir) / name).string();
    if (const std::string why = overwrites_input("-o", out, database_files(a.db)); !why.empty()) {
      std::cerr << "vivfarm report: " << why << "\n";
      return kExitBadInput;
    }
  }
  if (auto probe = storage::StudyDb::open_read_only(a.db); !probe) {  // not a study: bad input
    std::cerr << "vivfarm report: " << probe.error().message << "\n";
    return kExitBadInput;
  }
  ProgressBar bar;
  report::ReportOptions options;
  options.db = a.db;
  options.out_dir = a.out_dir;
  options.png_scale = a.png_scale;
  options.progress = [&bar](const report::RerunProgress& p) { bar.show(p); };
  auto files = report::write_report(options);
  if (!files) {
    std::cerr << "vivfarm report: " << files.error().message << "\n";
    return kExitFailure;
  }
  for (const auto& m : files->missing) std::cerr << "vivfarm report: " << m << "\n";
  std::printf("wrote %s, %s and %zu figure files (SVG and PNG) in %.2f s (re-runs %.2f s)\n",
              files->html.string().c_str(), files->json.string().c_str(), files->figures.size(),
              files->wall_s, files->rerun_wall_s);
  return kExitOk;
}

const RegisterCommand reg(65, "report", [](CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand(
      "report",
      "Draw a study's results as the paper draws them: one offline HTML page, every figure as SVG and PNG");
  cmd->add_option("--db", args->db, "study database (read only; never written)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option(
         "-o,--out", args->out_dir,
         "folder for report.html, report.json and the figures (made if missing; their files replaced)")
      ->required()
      ->check(non_empty("a folder"));
  cmd->add_option("--png-scale", args->png_scale, "PNG pixels per CSS pixel of the figures")
      ->default_val(2.0)
      ->check(CLI::Range(0.25, 8.0));
  cmd->footer(
      "Re-runs the baseline and the selected design with the study's settings for their time series (a "
      "progress bar on stderr) and says whether they reproduce the recorded results. Works on a running "
      "study: it shows what is recorded and says what is missing.\n"
      "Exit codes: 0 ok, 1 a file cannot be written, 2 bad input (not a study database, bad arguments).");
  cmd->callback([args, &exit_code] { exit_code = run_report(*args); });
});

}  // namespace
}  // namespace vivfarm::cli
