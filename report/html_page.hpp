// The report's page: one HTML file with its style and every figure inline (SVG), no script
// and nothing fetched (its Content-Security-Policy allows no network), so that it opens
// offline. Tables carry each number's exact value in a data-value attribute beside the
// rounded text a reader sees.
#pragma once

#include <string>

#include "report/report_content.hpp"

namespace vivfarm::report {

std::string html_page(const ReportContent& content);

}  // namespace vivfarm::report
