#include "results/robust_export.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "results/csv_format.hpp"
#include "results/internal/export_cells.hpp"
#include "results/objectives.hpp"
#include "results/robust_study.hpp"

namespace vivfarm::results {
namespace {

using cells::append;

std::string objective_unit(const std::string& name) { return name.rfind("P2P", 0) == 0 ? "_m" : "_J"; }

// Where a design stands: "baseline", "failed", "racing" (still in the race), "stopped", or
// "done" (a study without a race).
std::string status_of(const DesignAggregate& a, bool races, bool race_over) {
  if (a.baseline) return "baseline";
  if (a.failed) return "failed";
  if (!races) return "done";
  if (!a.in_race) return "stopped";
  return race_over ? "finalist" : "racing";
}

}  // namespace

std::int64_t write_robust_export(const storage::StudySnapshot& snapshot, ExportKind kind, std::ostream& out,
                                 const ExportOptions& options) {
  const study::StudyDefinition& d = snapshot.definition;
  auto study = RobustStudy::from_snapshot(snapshot);
  if (!study) return 0;
  const std::vector<DesignAggregate> designs = study->designs();
  const std::vector<std::int64_t> front = study->front();
  const std::optional<std::int64_t> selected = study->selected();
  const std::set<std::int64_t> on_front(front.begin(), front.end());

  // A design's definition: its first case.
  std::map<std::int64_t, const study::CaseDef*> definition_of;
  for (const auto& c : snapshot.cases) definition_of.emplace(c.definition.design_id, &c.definition);
  const std::vector<std::string> fields =
      options.deck_fields ? cells::deck_field_paths(snapshot.cases) : std::vector<std::string>{};

  std::vector<std::string> header{"design_id"};
  if (kind == ExportKind::results) append(header, {"is_baseline", "status"});
  append(header, {"scenarios", "scenarios_planned"});
  for (const auto& name : d.variable_names) header.push_back(csv::field(name));
  for (const auto& path : fields) header.push_back(csv::field(path));
  for (const auto& name : d.objective_names) {
    const std::string col = name + objective_unit(name);
    append(header, {csv::field(col), csv::field(col + "_sd"), csv::field(col + "_se")});
  }
  for (const auto& name : d.objective_names) header.push_back(csv::field("d_" + name + "_pct"));
  append(header, {"norm", "norm_se"});
  if (kind == ExportKind::results) header.push_back("on_front");
  header.push_back("selected");
  csv::write_row(out, header);

  // The baseline's aggregate over each design's own scenarios, for the d_ columns.
  const DesignAggregate* base = nullptr;
  for (const auto& a : designs)
    if (a.baseline) base = &a;
  std::int64_t rows = 0;
  for (const DesignAggregate& a : designs) {
    if (kind == ExportKind::pareto && on_front.count(a.design_id) == 0) continue;
    std::vector<std::string> row{std::to_string(a.design_id)};
    if (kind == ExportKind::results)
      append(row, {a.baseline ? "1" : "0", status_of(a, study->races(), study->race_over())});
    append(row, {std::to_string(a.scenarios_done), std::to_string(a.scenarios_planned)});
    const study::CaseDef* def = definition_of.at(a.design_id);
    append(row, cells::design_cells(d, *def));
    append(row, cells::deck_field_cells(fields, *def));
    for (std::size_t j = 0; j < d.objective_names.size(); ++j) {
      const bool has = j < a.objectives.value.size();
      append(row, {has ? csv::number(a.objectives.value[j]) : "", has ? csv::number(a.objectives.sd[j]) : "",
                   has ? csv::number(a.objectives.se[j]) : ""});
    }
    const std::vector<double> reference =
        base ? study->baseline_aggregate_over(a.design_id) : std::vector<double>{};
    for (std::size_t j = 0; j < d.objective_names.size(); ++j) {
      const bool has = j < a.objectives.value.size() && j < reference.size();
      row.push_back(has ? csv::number(normalised_percent(a.objectives.value[j], reference[j])) : "");
    }
    append(row, {csv::number(a.norm), csv::number(a.norm_se)});
    if (kind == ExportKind::results) row.push_back(on_front.count(a.design_id) ? "1" : "0");
    row.push_back(selected && *selected == a.design_id ? "1" : "0");
    csv::write_row(out, row);
    ++rows;
  }
  return rows;
}

std::int64_t write_cases_export(const storage::StudySnapshot& snapshot, std::ostream& out) {
  const study::StudyDefinition& d = snapshot.definition;
  std::map<std::int64_t, const storage::CaseResult*> result_of;
  for (const auto& r : snapshot.results) result_of[r.case_id] = &r;
  std::vector<std::string> header{
      "case_id",         "design_id",    "scenario", "round",       "scenario_source", "weight",
      "scale",           "time_shift_s", "shear",    "is_baseline", "status",          "failure_kind",
      "failure_message", "failure_t_s",  "attempts", "E_VIV_J",     "E_drag_J"};
  for (std::size_t k = 1; k <= d.settings.sensor_z.size(); ++k)
    header.push_back("P2P" + std::to_string(k) + "_m");
  append(header, {"steps", "dt_s", "scheme", "wall_s", "worker"});
  csv::write_row(out, header);
  std::int64_t rows = 0;
  for (const auto& c : snapshot.cases) {
    if (c.state != storage::CaseState::done && c.state != storage::CaseState::failed) continue;
    const study::CaseDef& def = c.definition;
    std::vector<std::string> row{std::to_string(def.id), std::to_string(def.design_id)};
    const study::Scenario* s = nullptr;
    if (d.robust && def.scenario && static_cast<std::size_t>(*def.scenario) < d.robust->scenarios.size())
      s = &d.robust->scenarios[static_cast<std::size_t>(*def.scenario)];
    if (s) {
      append(row, {std::to_string(s->index), std::to_string(def.round), csv::field(s->source_name),
                   csv::number(s->weight), csv::number(s->perturbation.scale),
                   csv::number(s->perturbation.time_shift), csv::number(s->perturbation.shear)});
    } else {
      append(row, {"", std::to_string(def.round), "", "", "", "", ""});
    }
    const bool failed = c.state == storage::CaseState::failed;
    append(row, {def.is_baseline() ? "1" : "0", storage::to_string(c.state),
                 failed ? csv::field(c.failure_kind) : "", failed ? csv::field(c.failure_message) : "",
                 failed ? csv::number(c.failure_t_s) : "", std::to_string(c.attempts)});
    auto found = result_of.find(def.id);
    const storage::CaseResult* r = found == result_of.end() ? nullptr : found->second;
    if (r) {
      append(row, {csv::number(r->metrics.e_viv), csv::number(r->metrics.e_drag)});
      for (double p : r->metrics.p2p) row.push_back(csv::number(p));
      append(row, {std::to_string(r->stats.steps), csv::number(r->stats.dt_s), csv::field(r->stats.scheme),
                   csv::number(r->wall_s), csv::field(r->worker)});
    } else {
      row.resize(row.size() + 2 + d.settings.sensor_z.size() + 5);
    }
    csv::write_row(out, row);
    ++rows;
  }
  return rows;
}

}  // namespace vivfarm::results
