#include "report/study_digest.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "results/objectives.hpp"
#include "results/race_policy.hpp"
#include "results/robust_study.hpp"
#include "results/study_front.hpp"

namespace vivfarm::report {
namespace {

std::vector<double> percent_changes(const std::vector<double>& j, const std::vector<double>& reference) {
  std::vector<double> d;
  for (std::size_t k = 0; k < j.size() && k < reference.size(); ++k)
    d.push_back(results::normalised_percent(j[k], reference[k]));
  return d;
}

void digest_plain(const storage::StudySnapshot& s, StudyDigest& out) {
  const results::StudyFront front =
      results::rebuild_front(s.cases, s.results, s.definition.objective_names.size());
  out.baseline = front.baseline;
  out.selected = front.selected;
  out.baseline_cases[-1] = 0;
  std::map<std::int64_t, const study::CaseDef*> def_of;
  for (const auto& c : s.cases) def_of[c.definition.id] = &c.definition;
  for (const auto& r : s.results) {
    const study::CaseDef* def = def_of.count(r.case_id) ? def_of.at(r.case_id) : nullptr;
    if (!def) continue;
    if (def->is_baseline()) {
      out.baseline_cases[-1] = def->id;
      continue;
    }
    DesignPoint p;
    p.design_id = p.case_id = r.case_id;
    p.design = def->design;
    p.objectives = results::objectives_of(r.metrics);
    if (front.baseline) {
      p.reference = *front.baseline;
      p.d_pct = percent_changes(p.objectives, p.reference);
    }
    p.on_front = front.archive.contains(r.case_id);
    p.selected = front.selected && *front.selected == r.case_id;
    out.designs.push_back(std::move(p));
  }
}

Status digest_robust(const storage::StudySnapshot& s, StudyDigest& out) {
  auto study = results::RobustStudy::from_snapshot(s);
  if (!study) return study.error();
  const study::RobustPlan& plan = *s.definition.robust;
  out.races = study->races();
  if (plan.race) out.confidence = plan.race->confidence;
  const std::vector<std::int64_t> front = study->front();
  const std::set<std::int64_t> on_front(front.begin(), front.end());
  out.selected = study->selected();

  // Each design's runs with a result, by scenario: the run whose series stand for it.
  std::set<std::int64_t> has_result;
  for (const auto& r : s.results) has_result.insert(r.case_id);
  std::map<std::int64_t, std::map<std::int64_t, std::int64_t>> runs;  // design -> scenario -> case
  std::map<std::int64_t, const study::CaseDef*> def_of;
  for (const auto& c : s.cases) {
    const study::CaseDef& d = c.definition;
    def_of.emplace(d.design_id, &d);
    if (has_result.count(d.id)) runs[d.design_id].emplace(d.scenario.value_or(-1), d.id);
  }
  if (runs.count(0))
    for (const auto& [scenario, id] : runs.at(0)) out.baseline_cases[scenario] = id;
  for (const results::DesignAggregate& a : study->designs()) {
    if (a.baseline) {
      out.baseline = a.objectives.value;
      continue;
    }
    if (a.failed || a.scenarios_done == 0 || !runs.count(a.design_id)) continue;
    DesignPoint p;
    p.design_id = a.design_id;
    const auto& first = *runs.at(a.design_id).begin();
    p.scenario = first.first >= 0 ? std::optional<std::int64_t>(first.first) : std::nullopt;
    p.case_id = first.second;
    if (def_of.count(a.design_id)) p.design = def_of.at(a.design_id)->design;
    p.objectives = a.objectives.value;
    p.scenarios = a.scenarios_done;
    if (out.baseline && !out.baseline->empty()) {  // designs() gives the baseline first
      p.reference = study->baseline_aggregate_over(a.design_id);
      p.d_pct = percent_changes(p.objectives, p.reference);
    }
    p.on_front = on_front.count(a.design_id) > 0;
    p.selected = out.selected && *out.selected == a.design_id;
    if (p.on_front && !p.reference.empty()) {
      for (const auto& change : study->change_against_baseline(a.design_id, out.confidence)) {
        p.low_pct.push_back(change.low);
        p.high_pct.push_back(change.high);
      }
    }
    out.designs.push_back(std::move(p));
  }
  if (out.baseline && out.baseline->empty()) out.baseline.reset();

  // The race's rounds: the selected design's norm with its interval at the study's confidence.
  for (const storage::RaceRoundRecord& record : s.race_rounds) {
    auto decision = results::decision_from_json(record.decision_json);
    if (!decision)
      return Error{"race round " + std::to_string(record.round) + ": " + decision.error().message};
    RaceRound round;
    round.round = record.round;
    for (const auto& c : s.cases)
      if (c.definition.round <= record.round) ++round.cases_run;
    round.selected = decision->selected;
    round.norm = round.low = round.high = std::nan("");
    for (const results::DesignStanding& standing : decision->standings) {
      if (standing.alive) ++round.designs_racing;
      if (!decision->selected || standing.id != *decision->selected) continue;
      round.norm = standing.norm;
      const std::int64_t blocks = standing.scenarios / std::max<std::int64_t>(1, plan.scenarios_per_block);
      if (blocks > 1 && std::isfinite(standing.norm_se)) {
        const double t =
            results::student_t_quantile((1 + out.confidence) / 2, static_cast<std::size_t>(blocks - 1));
        round.low = standing.norm - t * standing.norm_se;
        round.high = standing.norm + t * standing.norm_se;
      }
    }
    out.race.push_back(round);
  }
  return ok_status();
}

std::string count_text(std::int64_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

}  // namespace

const DesignPoint* StudyDigest::design(std::int64_t id) const {
  for (const auto& d : designs)
    if (d.design_id == id) return &d;
  return nullptr;
}

std::int64_t StudyDigest::baseline_case_for(const DesignPoint& point) const {
  const auto it = baseline_cases.find(point.scenario.value_or(-1));
  if (it != baseline_cases.end()) return it->second;
  return baseline_cases.empty() ? 0 : baseline_cases.begin()->second;
}

Expected<StudyDigest> digest_study(const storage::StudySnapshot& s) {
  StudyDigest out;
  const study::StudyDefinition& d = s.definition;
  out.name = d.name;
  out.robust = d.robust.has_value();
  out.counts = storage::count_states(s.cases);
  out.variable_names = d.variable_names;
  out.objective_names = d.objective_names;
  out.sensor_z = d.settings.sensor_z;
  if (out.robust) {
    if (auto made = digest_robust(s, out); !made) return made.error();
  } else {
    digest_plain(s, out);
  }

  const storage::StateCounts& n = out.counts;
  if (n.done == 0) {
    out.missing.push_back("no case has a result yet (" + count_text(n.pending, "case", "cases") +
                          " pending, " + std::to_string(n.leased) + " running, " + std::to_string(n.failed) +
                          " failed): the performance maps, the selected design and its table need results");
  } else {
    if (!out.baseline)
      out.missing.push_back(
          "the baseline (case 0) has no result yet: every value is normalised to it, so the performance "
          "maps, the changes against it and the selected design wait for it");
    if (out.designs.empty())
      out.missing.push_back("no design has a result yet");
    else if (!out.selected && out.baseline)
      out.missing.push_back(
          "no design is selected yet (none is on the front with the first round's scenarios)");
  }
  if (n.pending + n.leased > 0)
    out.missing.push_back("the study is not finished: " + std::to_string(n.done + n.failed) + " of " +
                          std::to_string(n.total()) +
                          " cases have an outcome; this report shows what is recorded now");
  if (n.failed > 0)
    out.missing.push_back(count_text(n.failed, "case", "cases") + " failed and " +
                          (n.failed == 1 ? "is" : "are") + " not drawn (`vivfarm export results` lists why)");
  return out;
}

}  // namespace vivfarm::report
