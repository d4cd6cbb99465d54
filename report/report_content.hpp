// Everything one report shows, gathered before it is written: the page (html_page.hpp) and
// report.json (report_json.hpp) are two views of this, so their numbers are the same.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "report/bnes_table.hpp"
#include "report/figure.hpp"
#include "report/study_digest.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::report {

// A case the report ran again.
struct RerunEntry {
  std::string role;  // "baseline" or "selected"
  std::int64_t case_id = 0;
  std::optional<std::int64_t> scenario;
  std::string status;  // "ok", "diverged", "cancelled", or "error"
  std::string error;   // why it could not run
  double wall_s = 0;   // s
  std::int64_t steps = 0;
  double dt = 0;            // s
  bool has_stored = false;  // the case has a recorded result
  bool matches_stored = false;
  double e_viv = 0, e_drag = 0;  // J, the re-run's
  std::vector<double> p2p;       // m
};

struct FigureEntry {
  Figure figure;
  std::string svg;
  std::string section;             // the page's heading for it
  std::string caption;             // which figure of the paper it is, and how to read it
  std::string svg_file, png_file;  // names in the report's folder
};

struct ReportContent {
  std::string db_path;
  const study::StudyDefinition* definition = nullptr;
  const StudyDigest* digest = nullptr;
  std::optional<std::int64_t> selected_case;  // the run the selected design's series come from
  std::vector<BnesRow> bnes;                  // the selected design's BNES, top first
  std::string bnes_note;                      // why there is no table, when there is none
  std::vector<RerunEntry> reruns;
  std::vector<FigureEntry> figures;
  std::string spectra_note;
  std::vector<std::string> missing;
  std::string generated_by = "vivfarm 0.1.0";
};

}  // namespace vivfarm::report
