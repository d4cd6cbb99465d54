#include "results/csv_export.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <system_error>

#include "results/csv_format.hpp"
#include "results/internal/export_cells.hpp"
#include "results/robust_export.hpp"
#include "results/study_front.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::results {
namespace {

using cells::append;
using cells::deck_field_cells;
using cells::deck_field_paths;
using cells::design_cells;

// Raw metrics then dK of each objective; all blank when there is no result.
std::vector<std::string> metric_cells(const storage::CaseResult* r, const std::optional<Objectives>& base,
                                      std::size_t sensors) {
  std::vector<std::string> cells;
  if (!r) {
    cells.assign(2 + sensors + 2 + sensors, "");
    return cells;
  }
  cells.push_back(csv::number(r->metrics.e_viv));
  cells.push_back(csv::number(r->metrics.e_drag));
  for (double p : r->metrics.p2p) cells.push_back(csv::number(p));
  const Objectives j = objectives_of(r->metrics);
  for (std::size_t k = 0; k < j.size(); ++k) {
    cells.push_back(base ? csv::number(normalised_percent(j[k], (*base)[k])) : std::string());
  }
  return cells;
}

std::vector<std::string> header(const study::StudyDefinition& d, ExportKind kind,
                                const std::vector<std::string>& fields) {
  std::vector<std::string> h{"case_id"};
  if (kind == ExportKind::results) {
    append(h, {"is_baseline", "status", "failure_kind", "failure_message", "failure_t_s", "attempts"});
  }
  for (const auto& name : d.variable_names) h.push_back(csv::field(name));
  for (const auto& path : fields) h.push_back(csv::field(path));
  append(h, {"E_VIV_J", "E_drag_J"});
  for (std::size_t k = 1; k <= d.settings.sensor_z.size(); ++k) h.push_back("P2P" + std::to_string(k) + "_m");
  for (const auto& name : d.objective_names) h.push_back(csv::field("d_" + name + "_pct"));
  if (kind == ExportKind::results) h.push_back("on_front");
  h.push_back("selected");
  if (kind == ExportKind::results) {
    append(h, {"steps", "dt_s", "scheme", "wall_s", "worker"});
  }
  return h;
}

}  // namespace

std::int64_t write_export_csv(const storage::StudySnapshot& snapshot, ExportKind kind, std::ostream& out,
                              const ExportOptions& options) {
  if (kind == ExportKind::cases) return write_cases_export(snapshot, out);
  if (snapshot.definition.robust) return write_robust_export(snapshot, kind, out, options);
  const study::StudyDefinition& d = snapshot.definition;
  std::map<std::int64_t, const storage::CaseResult*> result_of;
  for (const auto& r : snapshot.results) result_of[r.case_id] = &r;
  const StudyFront front = rebuild_front(snapshot.cases, snapshot.results, d.objective_names.size());

  const std::vector<std::string> fields =
      options.deck_fields ? deck_field_paths(snapshot.cases) : std::vector<std::string>{};
  csv::write_row(out, header(d, kind, fields));
  std::int64_t rows = 0;
  for (const auto& c : snapshot.cases) {
    const std::int64_t id = c.definition.id;
    const bool on_front = front.archive.contains(id);
    const bool selected = front.selected && *front.selected == id;
    auto found = result_of.find(id);
    const storage::CaseResult* r = found == result_of.end() ? nullptr : found->second;
    if (kind == ExportKind::pareto && !on_front) continue;
    if (kind == ExportKind::results && c.state != storage::CaseState::done &&
        c.state != storage::CaseState::failed) {
      continue;
    }
    std::vector<std::string> row{std::to_string(id)};
    if (kind == ExportKind::results) {
      const bool failed = c.state == storage::CaseState::failed;
      append(row, {c.definition.is_baseline() ? "1" : "0", storage::to_string(c.state),
                   failed ? csv::field(c.failure_kind) : "", failed ? csv::field(c.failure_message) : "",
                   failed ? csv::number(c.failure_t_s) : "", std::to_string(c.attempts)});
    }
    append(row, design_cells(d, c.definition));
    append(row, deck_field_cells(fields, c.definition));
    append(row, metric_cells(r, front.baseline, d.settings.sensor_z.size()));
    if (kind == ExportKind::results) row.push_back(on_front ? "1" : "0");
    row.push_back(selected ? "1" : "0");
    if (kind == ExportKind::results) {
      if (r) {
        append(row, {std::to_string(r->stats.steps), csv::number(r->stats.dt_s), csv::field(r->stats.scheme),
                     csv::number(r->wall_s), csv::field(r->worker)});
      } else {
        append(row, {"", "", "", "", ""});
      }
    }
    csv::write_row(out, row);
    ++rows;
  }
  return rows;
}

Expected<std::int64_t> export_csv_file(const std::string& db_path, ExportKind kind,
                                       const std::string& csv_path, const ExportOptions& options) {
  auto db = storage::StudyDb::open_read_only(db_path);
  if (!db) return db.error();
  auto snapshot = db->load_snapshot();
  if (!snapshot) return snapshot.error();

  const std::string tmp = csv_path + ".tmp." + std::to_string(::getpid());
  std::int64_t rows = 0;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) {
      const int err = errno;
      const std::filesystem::path folder = std::filesystem::path(csv_path).parent_path();
      std::error_code ec;
      if (!folder.empty() && !std::filesystem::is_directory(folder, ec))
        return Error{"export " + csv_path + ": no folder " + folder.string()};
      return Error{"export " + csv_path + ": cannot write " + tmp + ": " + std::strerror(err)};
    }
    rows = write_export_csv(*snapshot, kind, out, options);
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      return Error{"export " + csv_path + ": write failed on " + tmp + " (disk full?)"};
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, csv_path, ec);
  if (ec) {
    const std::string why = ec.message();  // before the clean-up reuses ec
    std::filesystem::remove(tmp, ec);
    return Error{"export " + csv_path + ": cannot move " + tmp + " into place: " + why};
  }
  return rows;
}

}  // namespace vivfarm::results
