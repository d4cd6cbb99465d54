#include "report/report_json.hpp"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace vivfarm::report {
namespace {

using nlohmann::json;

json numbers(const std::vector<double>& v) {
  json out = json::array();
  for (double x : v) out.push_back(std::isfinite(x) ? json(x) : json(nullptr));
  return out;
}

json number(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

// Marks a figure draws, by class: dots and cells with finite positions, error bars' points.
json marks_of(const Figure& f) {
  std::map<std::string, std::int64_t> count;
  for (const Panel& p : f.panels) {
    for (const DotSeries& d : p.dots)
      for (std::size_t i = 0; i < d.x.size() && i < d.y.size(); ++i)
        if (std::isfinite(d.x[i]) && std::isfinite(d.y[i])) ++count[d.css_class];
    if (!p.cells.empty()) count[p.cell_class] += static_cast<std::int64_t>(p.cells.size());
  }
  json out = json::object();
  for (const auto& [k, v] : count) out[k] = v;
  return out;
}

}  // namespace

std::string report_json(const ReportContent& c) {
  const StudyDigest& d = *c.digest;
  json j;
  j["study"] = d.name;
  j["db"] = c.db_path;
  j["robust"] = d.robust;
  j["races"] = d.races;
  j["generated_by"] = c.generated_by;
  j["counts"] = {{"total", d.counts.total()},
                 {"done", d.counts.done},
                 {"leased", d.counts.leased},
                 {"pending", d.counts.pending},
                 {"failed", d.counts.failed}};
  j["objective_names"] = d.objective_names;
  j["variable_names"] = d.variable_names;
  j["sensor_z"] = d.sensor_z;
  j["baseline"] = d.baseline ? json{{"objectives", numbers(*d.baseline)}} : json(nullptr);
  json selected = nullptr;
  if (const DesignPoint* s = d.selected ? d.design(*d.selected) : nullptr) {
    selected = {{"design_id", s->design_id},
                {"case_id", s->case_id},
                {"scenario", s->scenario ? json(*s->scenario) : json(nullptr)},
                {"scenarios", s->scenarios},
                {"design", s->design},
                {"objectives", numbers(s->objectives)},
                {"reference", numbers(s->reference)},
                {"d_pct", numbers(s->d_pct)},
                {"low_pct", numbers(s->low_pct)},
                {"high_pct", numbers(s->high_pct)}};
    json bnes = json::array();
    for (const BnesRow& r : c.bnes)
      bnes.push_back({{"number", r.number},
                      {"point_id", r.point_id},
                      {"chord_type", r.chord_type},
                      {"depth_m", number(r.depth_m)},
                      {"mass_kg", number(r.mass_kg)},
                      {"EA_N", number(r.ea_n)},
                      {"BA_Ns", number(r.ba_ns)},
                      {"phi0_deg", number(r.phi0_deg)}});
    selected["bnes"] = bnes;
  }
  j["selected"] = selected;
  json designs = json::array(), front = json::array();
  for (const DesignPoint& p : d.designs) {
    designs.push_back({{"design_id", p.design_id}, {"on_front", p.on_front}, {"d_pct", numbers(p.d_pct)}});
    if (p.on_front) front.push_back(p.design_id);
  }
  j["designs"] = designs;
  j["front"] = front;
  json reruns = json::array();
  for (const RerunEntry& e : c.reruns)
    reruns.push_back({{"role", e.role},
                      {"case_id", e.case_id},
                      {"scenario", e.scenario ? json(*e.scenario) : json(nullptr)},
                      {"status", e.status},
                      {"error", e.error},
                      {"wall_s", e.wall_s},
                      {"steps", e.steps},
                      {"dt_s", e.dt},
                      {"E_VIV_J", number(e.e_viv)},
                      {"E_drag_J", number(e.e_drag)},
                      {"P2P_m", numbers(e.p2p)},
                      {"has_stored", e.has_stored},
                      {"matches_stored", e.matches_stored}});
  j["reruns"] = reruns;
  json race = json::array();
  for (const RaceRound& r : d.race)
    race.push_back({{"round", r.round},
                    {"cases_run", r.cases_run},
                    {"designs_racing", r.designs_racing},
                    {"selected", r.selected ? json(*r.selected) : json(nullptr)},
                    {"norm", number(r.norm)},
                    {"low", number(r.low)},
                    {"high", number(r.high)}});
  j["race"] = race;
  json figures = json::array();
  for (const FigureEntry& e : c.figures)
    figures.push_back(
        {{"id", e.figure.id}, {"svg", e.svg_file}, {"png", e.png_file}, {"marks", marks_of(e.figure)}});
  j["figures"] = figures;
  j["spectra_note"] = c.spectra_note;
  j["missing"] = c.missing;
  return j.dump(1) + "\n";
}

}  // namespace vivfarm::report
