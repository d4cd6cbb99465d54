#include "web/status_document.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>

#include "results/objectives.hpp"
#include "results/pareto_archive.hpp"
#include "results/robust_study.hpp"
#include "results/robust_summary.hpp"
#include "results/study_front.hpp"
#include "study/case_json.hpp"

namespace vivfarm::web {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A number kept to 6 significant digits (what a plot or a table shows; it keeps the
// document of a 10,000-design study small), or null for a NaN or an infinity.
json number(double v) {
  if (!std::isfinite(v)) return nullptr;
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return std::strtod(text, nullptr);
}

json numbers(const std::vector<double>& values) {
  json out = json::array();
  for (double v : values) out.push_back(number(v));
  return out;
}

// Each objective over the baseline's (1 = as the baseline); empty without a reference.
std::vector<double> ratios(const std::vector<double>& j, const std::vector<double>& reference) {
  std::vector<double> out;
  if (reference.size() < j.size()) return out;
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(reference[k] != 0 && std::isfinite(reference[k]) ? j[k] / std::abs(reference[k]) : kNaN);
  return out;
}

std::vector<double> percents(const std::vector<double>& j, const std::vector<double>& reference) {
  std::vector<double> out;
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(k < reference.size() ? results::normalised_percent(j[k], reference[k]) : kNaN);
  return out;
}

json counts_json(std::uint64_t total, std::uint64_t done, std::uint64_t failed, std::uint64_t running,
                 std::uint64_t pending) {
  return {{"total", total}, {"done", done}, {"failed", failed}, {"running", running}, {"pending", pending}};
}

json coordinator_json(const CoordinatorReading& live) {
  json out = {{"endpoint", live.endpoint}, {"reachable", live.reply.has_value()}};
  if (!live.reply) {
    out["error"] = live.error;
    return out;
  }
  const wire::StatusReply& s = *live.reply;
  const wire::RejectedFrames& r = s.rejected();
  out["study_key"] = s.study_key();
  out["cases"] = counts_json(s.cases_total(), s.done(), s.failed(), s.running(), s.pending());
  out["workers_alive"] = s.workers_alive();
  out["worker_slots"] = s.worker_slots();
  out["results_per_s"] = number(s.results_per_s());
  out["eta_s"] = s.eta_s() >= 0 ? number(s.eta_s()) : json(nullptr);
  out["uptime_s"] = number(s.uptime_s());
  out["front_size"] = s.front_size();
  out["selected_case"] = s.selected_case() >= 0 ? json(s.selected_case()) : json(nullptr);
  out["retries"] = s.retries();
  out["duplicates"] = s.duplicates();
  out["rejected_frames"] = {{"malformed", r.malformed()},
                            {"oversized", r.oversized()},
                            {"wrong_version", r.wrong_version()},
                            {"unexpected", r.unexpected()},
                            {"unauthorized", r.unauthorized()}};
  return out;
}

// The top of the page: the counts (the coordinator's when it answered, else the database's),
// the rate and the ETA.
void put_progress(json& doc, const CoordinatorReading& live, const storage::StateCounts& stored) {
  if (live.reply) {
    const wire::StatusReply& s = *live.reply;
    doc["cases"] = counts_json(s.cases_total(), s.done(), s.failed(), s.running(), s.pending());
    doc["cases_from"] = "coordinator";
    doc["results_per_s"] = number(s.results_per_s());
    doc["eta_s"] = s.eta_s() >= 0 ? number(s.eta_s()) : json(nullptr);
    doc["workers_alive"] = s.workers_alive();
    doc["worker_slots"] = s.worker_slots();
  } else {
    doc["cases"] = counts_json(stored.total(), stored.done, stored.failed, stored.leased, stored.pending);
    doc["cases_from"] = "database";
    doc["results_per_s"] = nullptr;
    doc["eta_s"] = nullptr;
    doc["workers_alive"] = nullptr;
    doc["worker_slots"] = nullptr;
  }
}

// Every worker the database names: the cases it holds now and the last outcome it reported.
json workers_json(const storage::StudySnapshot& s, std::int64_t now_ms, std::size_t limit) {
  struct Seen {
    std::vector<std::int64_t> running;
    std::int64_t results = 0, failures = 0;
    std::int64_t last_ms = 0;
    std::int64_t last_case = -1;
    double last_wall_s = kNaN;
  };
  std::map<std::string, Seen> seen;
  for (const storage::CaseRecord& c : s.cases) {
    if (c.state == storage::CaseState::leased && !c.lease_worker.empty())
      seen[c.lease_worker].running.push_back(c.definition.id);
    if (c.state == storage::CaseState::failed && !c.failure_worker.empty()) ++seen[c.failure_worker].failures;
  }
  for (const storage::CaseResult& r : s.results) {
    if (r.worker.empty()) continue;
    Seen& w = seen[r.worker];
    ++w.results;
    if (r.recorded_ms >= w.last_ms) {
      w.last_ms = r.recorded_ms;
      w.last_case = r.case_id;
      w.last_wall_s = r.wall_s;
    }
  }
  std::vector<std::pair<std::string, Seen>> rows(seen.begin(), seen.end());
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    const bool a_busy = !a.second.running.empty(), b_busy = !b.second.running.empty();
    if (a_busy != b_busy) return a_busy;
    return a.second.last_ms > b.second.last_ms;
  });
  json out = json::array();
  for (std::size_t k = 0; k < rows.size() && k < limit; ++k) {
    const auto& [name, w] = rows[k];
    std::string word;
    if (w.last_case >= 0) {
      char text[96];
      std::snprintf(text, sizeof text, "case %lld done in %.3g s", static_cast<long long>(w.last_case),
                    w.last_wall_s);
      word = text;
    } else if (w.failures > 0) {
      word = "reported failures only";
    } else {
      word = "no result yet";
    }
    out.push_back({{"name", name},
                   {"running", w.running},
                   {"results", w.results},
                   {"failures", w.failures},
                   {"last_word", word},
                   {"last_case", w.last_case >= 0 ? json(w.last_case) : json(nullptr)},
                   {"last_heard_s", w.last_ms > 0 ? number(static_cast<double>(now_ms - w.last_ms) / 1000.0)
                                                  : json(nullptr)}});
  }
  return out;
}

json failures_json(const storage::StudySnapshot& s, std::size_t limit, std::int64_t& total) {
  json out = json::array();
  total = 0;
  for (auto c = s.cases.rbegin(); c != s.cases.rend(); ++c) {
    if (c->state != storage::CaseState::failed) continue;
    if (static_cast<std::size_t>(total++) >= limit) continue;
    out.push_back({{"case_id", c->definition.id},
                   {"design_id", c->definition.design_id},
                   {"baseline", c->definition.is_baseline()},
                   {"kind", c->failure_kind},
                   {"message", c->failure_message},
                   {"worker", c->failure_worker},
                   {"t_s", number(c->failure_t_s)}});
  }
  return out;
}

// [[name, value], ...] in the spec's order (then any the spec does not name).
json design_json(const std::map<std::string, double>& design, const std::vector<std::string>& order) {
  json out = json::array();
  for (const std::string& name : order)
    if (const auto v = design.find(name); v != design.end()) out.push_back({name, number(v->second)});
  for (const auto& [name, value] : design)
    if (std::find(order.begin(), order.end(), name) == order.end()) out.push_back({name, number(value)});
  return out;
}

struct MapPoint {
  std::int64_t id = 0;
  std::vector<double> j;       // raw objectives (robust: the aggregate over its scenarios)
  std::vector<double> ratio;   // over the baseline's; empty without one
  std::int64_t scenarios = 0;  // robust: runs with a result
};

json map_json(const std::vector<MapPoint>& points, const std::vector<double>& baseline,
              const std::set<std::int64_t>& front, std::optional<std::int64_t> selected) {
  json pts = json::array();
  for (const MapPoint& p : points) {
    json one = {{"id", p.id}, {"j", numbers(p.j)}, {"n", p.ratio.empty() ? json(nullptr) : numbers(p.ratio)}};
    if (front.count(p.id) != 0) one["front"] = true;
    if (selected && *selected == p.id) one["selected"] = true;
    if (p.scenarios > 0) one["scenarios"] = p.scenarios;
    pts.push_back(std::move(one));
  }
  return {{"normalised", !baseline.empty()},
          {"baseline", baseline.empty() ? json(nullptr) : numbers(baseline)},
          {"points", std::move(pts)}};
}

struct FrontRow {
  std::int64_t id = 0;
  std::vector<double> j, pct;
  double norm = kNaN;
};

json front_json(std::vector<FrontRow> rows, std::optional<std::int64_t> selected, std::size_t limit) {
  std::stable_sort(rows.begin(), rows.end(), [](const FrontRow& a, const FrontRow& b) {
    const double x = std::isfinite(a.norm) ? a.norm : std::numeric_limits<double>::infinity();
    const double y = std::isfinite(b.norm) ? b.norm : std::numeric_limits<double>::infinity();
    return x < y || (x == y && a.id < b.id);
  });
  json out = json::array();
  for (std::size_t k = 0; k < rows.size() && k < limit; ++k) {
    const FrontRow& r = rows[k];
    out.push_back({{"id", r.id},
                   {"selected", selected && *selected == r.id},
                   {"j", numbers(r.j)},
                   {"pct", numbers(r.pct)},
                   {"norm", number(r.norm)}});
  }
  return {{"size", rows.size()}, {"rows", std::move(out)}};
}

json change_json(const std::vector<std::string>& names,
                 const std::vector<results::RobustStudy::Change>& change, bool intervals) {
  json out = json::array();
  for (std::size_t k = 0; k < change.size() && k < names.size(); ++k) {
    json c = {{"objective", names[k]}, {"pct", number(change[k].pct)}};
    if (intervals) {
      c["low"] = number(change[k].low);
      c["high"] = number(change[k].high);
    }
    out.push_back(std::move(c));
  }
  return out;
}

// A plain study: one run per design, the front over the designs' J.
void put_plain_results(json& doc, const storage::StudySnapshot& s, const DocumentLimits& limits) {
  const study::StudyDefinition& def = s.definition;
  const results::StudyFront front = results::rebuild_front(s.cases, s.results, def.objective_names.size());
  const std::vector<double> baseline = front.baseline ? *front.baseline : std::vector<double>{};
  std::map<std::int64_t, const storage::CaseRecord*> by_id;
  for (const storage::CaseRecord& c : s.cases) by_id[c.definition.id] = &c;

  std::vector<MapPoint> points;
  for (const storage::CaseResult& r : s.results) {
    const auto c = by_id.find(r.case_id);
    if (c == by_id.end() || c->second->definition.is_baseline()) continue;
    MapPoint p;
    p.id = r.case_id;
    p.j = results::objectives_of(r.metrics);
    p.ratio = ratios(p.j, baseline);
    points.push_back(std::move(p));
  }
  std::set<std::int64_t> on_front;
  std::vector<FrontRow> rows;
  for (const results::ParetoMember& m : front.archive.members()) {
    on_front.insert(m.case_id);
    FrontRow row;
    row.id = m.case_id;
    row.j = m.objectives;
    row.pct = percents(m.objectives, baseline);
    if (!baseline.empty()) row.norm = results::scaled_norm(m.objectives, baseline);
    rows.push_back(std::move(row));
  }
  doc["designs_done"] = points.size();
  doc["map"] = map_json(points, baseline, on_front, front.selected);
  doc["front"] = front_json(std::move(rows), front.selected, limits.front_rows);
  doc["race"] = nullptr;
  doc["selected"] = nullptr;
  if (!front.selected) return;
  const auto c = by_id.find(*front.selected);
  if (c == by_id.end()) return;
  std::vector<results::RobustStudy::Change> change;
  for (const MapPoint& p : points) {
    if (p.id != *front.selected) continue;
    for (double pct : percents(p.j, baseline)) change.push_back({pct, pct, pct});
  }
  doc["selected"] = {{"kind", "case"},
                     {"id", *front.selected},
                     {"design", design_json(c->second->definition.design, def.variable_names)},
                     {"change_against_baseline", change_json(def.objective_names, change, false)}};
}

// A robust study: a design's point is its aggregate over its scenarios, against the
// baseline's aggregate over the same scenarios.
Status put_robust_results(json& doc, const storage::StudySnapshot& s, const DocumentLimits& limits) {
  const study::StudyDefinition& def = s.definition;
  auto study = results::RobustStudy::from_snapshot(s);
  if (!study) return study.error();
  auto summary = results::summarize_robust(s);
  if (!summary) return summary.error();
  const std::vector<std::int64_t> front_ids = study->front();
  const std::set<std::int64_t> on_front(front_ids.begin(), front_ids.end());
  std::vector<double> baseline;
  std::vector<MapPoint> points;
  std::vector<FrontRow> rows;
  for (const results::DesignAggregate& a : study->designs()) {
    if (a.baseline) {
      baseline = a.objectives.value;
      continue;
    }
    if (a.scenarios_done == 0 || a.objectives.value.empty()) continue;
    const std::vector<double> reference = study->baseline_aggregate_over(a.design_id);
    MapPoint p;
    p.id = a.design_id;
    p.j = a.objectives.value;
    p.ratio = ratios(p.j, reference);
    p.scenarios = a.scenarios_done;
    if (on_front.count(a.design_id) != 0)
      rows.push_back({a.design_id, a.objectives.value, percents(a.objectives.value, reference), a.norm});
    points.push_back(std::move(p));
  }
  doc["designs_done"] = points.size();
  doc["map"] = map_json(points, baseline, on_front, summary->selected);
  doc["front"] = front_json(std::move(rows), summary->selected, limits.front_rows);
  const results::RobustSummary& r = *summary;
  doc["race"] = nullptr;
  if (r.races) {
    doc["race"] = {{"round", r.round},
                   {"decisions", s.race_rounds.size()},
                   {"designs", r.designs},
                   {"designs_in_race", r.designs_in_race},
                   {"scenarios_per_design", r.scenarios_per_design},
                   {"runs_done", r.runs_done},
                   {"runs_planned", r.runs_planned},
                   {"budget", r.budget > 0 ? json(r.budget) : json(nullptr)},
                   {"ending", r.ending ? json(results::to_string(*r.ending)) : json(nullptr)},
                   {"confidence", number(r.confidence)},
                   {"p_best", number(r.p_best)},
                   {"resolved", r.resolved},
                   {"indistinguishable", r.indistinguishable},
                   {"runner_up", r.runner_up ? json(*r.runner_up) : json(nullptr)}};
  }
  doc["selected"] = nullptr;
  if (!r.selected) return ok_status();
  const study::CaseDef* chosen = nullptr;
  for (const storage::CaseRecord& c : s.cases)
    if (c.definition.design_id == *r.selected && chosen == nullptr) chosen = &c.definition;
  doc["selected"] = {
      {"kind", "design"},
      {"id", *r.selected},
      {"design", chosen != nullptr ? design_json(chosen->design, def.variable_names) : json::array()},
      {"norm", number(r.norm)},
      {"norm_se", number(r.norm_se)},
      {"confidence", number(r.confidence)},
      {"change_against_baseline", change_json(def.objective_names, r.change, true)}};
  return ok_status();
}

std::string dump(const json& doc) { return doc.dump(-1, ' ', false, json::error_handler_t::replace); }

}  // namespace

std::string status_document(const storage::StudySnapshot& snapshot, const CoordinatorReading& live,
                            const std::string& db, std::int64_t now_ms, const DocumentLimits& limits) {
  const study::StudyDefinition& def = snapshot.definition;
  json doc;
  doc["generated_ms"] = now_ms;
  doc["study"] = {{"name", def.name},
                  {"db", db},
                  {"robust", def.robust.has_value()},
                  {"objective_names", def.objective_names},
                  {"variable_names", def.variable_names},
                  {"sensors_z", numbers(def.settings.sensor_z)},
                  {"t_end_s", number(def.settings.t_end)},
                  {"scheme", def.settings.scheme}};
  doc["coordinator"] = coordinator_json(live);
  const storage::StateCounts stored = storage::count_states(snapshot.cases);
  put_progress(doc, live, stored);
  doc["stored_cases"] =
      counts_json(stored.total(), stored.done, stored.failed, stored.leased, stored.pending);
  doc["problems"] = json::array();
  if (!live.reply) doc["problems"].push_back("the coordinator did not answer: " + live.error);
  doc["workers"] = workers_json(snapshot, now_ms, limits.workers);
  std::int64_t failed = 0;
  doc["failures"] = failures_json(snapshot, limits.failures, failed);
  doc["failures_total"] = failed;
  for (const storage::CaseRecord& c : snapshot.cases) {
    if (!c.definition.is_baseline()) continue;
    doc["baseline"] = {
        {"state", storage::to_string(c.state)},
        {"failure", c.state == storage::CaseState::failed ? json(c.failure_message) : json(nullptr)}};
    break;
  }
  if (def.robust) {
    if (Status made = put_robust_results(doc, snapshot, limits); !made) {
      doc["problems"].push_back(made.error().message);
      doc["map"] = map_json({}, {}, {}, std::nullopt);
      doc["front"] = front_json({}, std::nullopt, 0);
      doc["selected"] = nullptr;
      doc["race"] = nullptr;
      doc["designs_done"] = 0;
    }
  } else {
    put_plain_results(doc, snapshot, limits);
  }
  const json& cases = doc["cases"];
  doc["complete"] = cases["pending"].get<std::uint64_t>() == 0 &&
                    cases["running"].get<std::uint64_t>() == 0 &&
                    (doc["race"].is_null() || !doc["race"]["ending"].is_null());
  return dump(doc);
}

std::string status_document_without_study(const CoordinatorReading& live, const std::string& db,
                                          const std::string& error, std::int64_t now_ms) {
  json doc;
  doc["generated_ms"] = now_ms;
  doc["study"] = {{"name", nullptr}, {"db", db}};
  doc["coordinator"] = coordinator_json(live);
  put_progress(doc, live, {});
  doc["problems"] = json::array({"the study database could not be read: " + error});
  if (!live.reply) doc["problems"].push_back("the coordinator did not answer: " + live.error);
  doc["workers"] = json::array();
  doc["failures"] = json::array();
  doc["failures_total"] = 0;
  doc["designs_done"] = 0;
  doc["map"] = map_json({}, {}, {}, std::nullopt);
  doc["front"] = front_json({}, std::nullopt, 0);
  doc["selected"] = nullptr;
  doc["race"] = nullptr;
  doc["complete"] = false;
  return dump(doc);
}

}  // namespace vivfarm::web
