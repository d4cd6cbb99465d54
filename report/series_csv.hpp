// One case's time series as one tidy CSV (docs/report.md, "A case's time series"): a row
// per output time, a column per quantity with its unit in its name, and the case's ids on
// every row so that files of several cases concatenate. Numbers in shortest round-trip form.
#pragma once

#include <cstdint>
#include <optional>
#include <ostream>

#include "report/run_series.hpp"

namespace vivfarm::report {

struct SeriesIds {
  std::int64_t case_id = 0;
  std::int64_t design_id = 0;
  std::optional<std::int64_t> scenario;  // blank in a plain study
};

// Columns: case_id, design_id, scenario, t_s, E_VIV_J, E_drag_J, P_VIV_W, P_drag_W,
// y_z<depth>_m per sensor, s_rel_<slider id>_m per slider. Returns the rows written.
std::int64_t write_series_csv(const RunSeries& series, const SeriesIds& ids, std::ostream& out);

}  // namespace vivfarm::report
