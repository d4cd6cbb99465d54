#include "report/series_csv.hpp"

#include <charconv>
#include <string>
#include <vector>

#include "results/csv_format.hpp"

namespace vivfarm::report {
namespace {

std::string shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

std::int64_t write_series_csv(const RunSeries& s, const SeriesIds& ids, std::ostream& out) {
  namespace csv = results::csv;
  std::vector<std::string> header{"case_id", "design_id", "scenario", "t_s",
                                  "E_VIV_J", "E_drag_J",  "P_VIV_W",  "P_drag_W"};
  for (double z : s.sensor_z) header.push_back(csv::field("y_z" + shortest(z) + "_m"));
  for (int id : s.slider_ids) header.push_back("s_rel_" + std::to_string(id) + "_m");
  csv::write_row(out, header);
  const std::string case_id = std::to_string(ids.case_id), design_id = std::to_string(ids.design_id);
  const std::string scenario = ids.scenario ? std::to_string(*ids.scenario) : "";
  std::vector<std::string> row;
  for (std::size_t i = 0; i < s.size(); ++i) {
    row = {case_id,
           design_id,
           scenario,
           csv::number(s.t[i]),
           csv::number(s.e_viv[i]),
           csv::number(s.e_drag[i]),
           csv::number(s.p_viv[i]),
           csv::number(s.p_drag[i])};
    for (const auto& y : s.sensor_y) row.push_back(csv::number(y[i]));
    for (const auto& x : s.slider_rel) row.push_back(csv::number(x[i]));
    csv::write_row(out, row);
  }
  return static_cast<std::int64_t>(s.size());
}

}  // namespace vivfarm::report
