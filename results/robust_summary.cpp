#include "results/robust_summary.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace vivfarm::results {

Expected<RobustSummary> summarize_robust(const storage::StudySnapshot& snapshot) {
  auto study = RobustStudy::from_snapshot(snapshot);
  if (!study) return study.error();
  RobustSummary s;
  const study::RobustPlan& plan = study->plan();
  s.races = study->races();
  s.round = study->current_round();
  s.budget = plan.race ? plan.race->budget : 0;
  s.confidence = plan.race ? plan.race->confidence : 0.95;
  s.ending = study->ending();
  s.objective_names = snapshot.definition.objective_names;
  s.scenarios_per_design = study->race_state().scenarios;
  s.runs_planned = static_cast<std::int64_t>(snapshot.cases.size());
  for (const auto& c : snapshot.cases)
    if (c.state == storage::CaseState::done || c.state == storage::CaseState::failed) ++s.runs_done;
  const std::vector<DesignAggregate> designs = study->designs();
  std::map<std::int64_t, const DesignAggregate*> by_id;
  for (const auto& a : designs) by_id[a.design_id] = &a;
  std::set<std::int64_t> ids;
  for (const auto& c : snapshot.cases)
    if (!c.definition.is_baseline()) ids.insert(c.definition.design_id);
  s.designs = static_cast<std::int64_t>(ids.size());
  const RaceState state = study->race_state();
  for (const RaceDesign& d : state.designs)
    if (d.alive && !d.failed) ++s.designs_in_race;
  s.selected = study->selected();
  if (s.selected) {
    if (auto it = by_id.find(*s.selected); it != by_id.end()) {
      s.norm = it->second->norm;
      s.norm_se = it->second->norm_se;
    }
    s.change = study->change_against_baseline(*s.selected, s.confidence);
  }
  if (!study->decisions().empty()) {
    const RaceDecision& last = study->decisions().back();
    s.p_best = last.p_best;
    s.resolved = last.resolved;
    s.indistinguishable = last.indistinguishable;
  }
  // The runner-up: the next least norm among the designs still in the race (or on the front).
  const std::vector<std::int64_t> front = study->front();
  double best = std::numeric_limits<double>::infinity();
  for (const auto& a : designs) {
    if (a.baseline || a.failed || (s.races && !a.in_race) || !s.selected || a.design_id == *s.selected)
      continue;
    if (!s.races && std::find(front.begin(), front.end(), a.design_id) == front.end()) continue;
    if (std::isfinite(a.norm) && a.norm < best) {
      best = a.norm;
      s.runner_up = a.design_id;
      s.runner_up_norm = a.norm;
    }
  }
  return s;
}

}  // namespace vivfarm::results
