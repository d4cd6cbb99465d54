// report.json: the numbers of the page for scripts (and the tests): the study's counts,
// the selected design with its objectives, changes against the baseline (export's d_
// columns, the same doubles) and BNES table, the re-runs and whether they reproduce the
// recorded results, every design's changes as the performance maps place them, and each
// figure's files and marks.
#pragma once

#include <string>

#include "report/report_content.hpp"

namespace vivfarm::report {

std::string report_json(const ReportContent& content);

}  // namespace vivfarm::report
