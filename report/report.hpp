// `vivfarm report`: a study's results as one self-contained HTML page that opens offline
// (no script, no network: every figure is inline SVG) and every figure also as an SVG and a
// PNG file, with the numbers behind them in report.json (docs/report.md).
//
// The study database is opened read-only and never written: the report works on a finished
// study and on one a coordinator is running (it shows what is recorded at that moment, and
// says what is missing). The baseline and the selected design are run again for their time
// series, with the study's own settings, so the re-runs are bit for bit the recorded runs
// (the page says whether they are).
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::report {

// Where the re-runs stand: one entry per run, t of t_end simulated (s).
struct RerunProgress {
  std::vector<std::string> labels;  // "baseline (case 0)", "selected design 17 (case 17)"
  std::vector<double> t, t_end;     // s
};

struct ReportOptions {
  std::filesystem::path db;
  std::filesystem::path out_dir;  // made if missing; the report's files are replaced
  double png_scale = 2;           // device pixels per CSS pixel of the PNGs
  // Called on the calling thread about ten times a second while the re-runs run, and once at
  // their end.
  std::function<void(const RerunProgress&)> progress;
};

struct ReportFiles {
  std::filesystem::path html;                  // DIR/report.html
  std::filesystem::path json;                  // DIR/report.json
  std::vector<std::filesystem::path> figures;  // DIR/<figure>.svg and .png, in page order
  std::vector<std::string> missing;            // what the page says it cannot show yet
  double rerun_wall_s = 0;                     // s, the re-runs' wall time
  double wall_s = 0;                           // s, the whole report's
};

// The names of every file the report may write into its folder (for a caller to check that
// none of them is the study database).
std::vector<std::string> report_file_names();

// Errors: the database is not a study (or cannot be read), the folder cannot be made or a
// file cannot be written. A study without results is not an error: its page says what is
// missing.
Expected<ReportFiles> write_report(const ReportOptions& options);

}  // namespace vivfarm::report
