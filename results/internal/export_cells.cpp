#include "results/internal/export_cells.hpp"

#include <algorithm>

#include "results/csv_format.hpp"

namespace vivfarm::results::cells {

std::vector<std::string> design_cells(const study::StudyDefinition& d, const study::CaseDef& c) {
  std::vector<std::string> cells;
  for (const auto& name : d.variable_names) {
    auto it = c.design.find(name);
    cells.push_back(it == c.design.end() ? std::string() : csv::number(it->second));
  }
  return cells;
}

std::vector<std::string> deck_field_paths(const std::vector<storage::CaseRecord>& cases) {
  std::vector<std::string> paths;
  for (const auto& c : cases) {
    for (const auto& [path, value] : c.definition.overrides) {
      if (std::find(paths.begin(), paths.end(), path) == paths.end()) paths.push_back(path);
    }
  }
  return paths;
}

// A field has one writer, so no path comes twice in a case's overrides.
std::vector<std::string> deck_field_cells(const std::vector<std::string>& paths, const study::CaseDef& c) {
  std::vector<std::string> cells;
  for (const auto& path : paths) {
    auto it = std::find_if(c.overrides.begin(), c.overrides.end(),
                           [&](const study::Override& o) { return o.first == path; });
    cells.push_back(it == c.overrides.end() ? std::string() : csv::number(it->second));
  }
  return cells;
}

void append(std::vector<std::string>& row, const std::vector<std::string>& more) {
  row.insert(row.end(), more.begin(), more.end());
}

}  // namespace vivfarm::results::cells
