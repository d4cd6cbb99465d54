#include "results/robust_study.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include "results/objectives.hpp"

namespace vivfarm::results {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double number_of(const json& v) { return v.is_number() ? v.get<double>() : kNaN; }

}  // namespace

RobustStudy::RobustStudy(const study::StudyDefinition& definition)
    : plan_(*definition.robust), objectives_(definition.objective_names.size()) {}

Expected<RobustStudy> RobustStudy::from_snapshot(const storage::StudySnapshot& snapshot) {
  if (!snapshot.definition.robust) return Error{"the study has no scenarios"};
  RobustStudy study(snapshot.definition);
  for (const storage::CaseRecord& c : snapshot.cases) study.add_case(c.definition, c.state);
  for (const storage::CaseResult& r : snapshot.results) study.offer_result(r);
  for (const storage::CaseRecord& c : snapshot.cases)
    if (c.state == storage::CaseState::failed) study.offer_failure(c.definition.id);
  for (const storage::RaceRoundRecord& record : snapshot.race_rounds) {
    auto decision = decision_from_json(record.decision_json);
    if (!decision)
      return Error{"race round " + std::to_string(record.round) + ": " + decision.error().message};
    study.apply_decision(record.round, *decision);
  }
  return study;
}

AggregateRule RobustStudy::rule() const {
  AggregateRule rule;
  rule.kind =
      aggregate_kind_from(plan_.aggregate).ok() ? *aggregate_kind_from(plan_.aggregate) : AggregateKind::mean;
  rule.cvar_level = plan_.cvar_level;
  return rule;
}

void RobustStudy::add_case(const study::CaseDef& c, storage::CaseState state) {
  changed();
  Design& d = designs_[c.design_id];
  if (d.planned == 0) {
    d.id = c.design_id;
    d.baseline = c.is_baseline();
    d.definition = c;
  }
  ++d.planned;
  case_design_[c.id] = c.design_id;
  case_scenario_[c.id] = c.scenario.value_or(0);
  case_round_[c.id] = c.round;
  current_round_ = std::max(current_round_, c.round);
  const bool final = state == storage::CaseState::done || state == storage::CaseState::failed;
  final_[c.id] = final;
  if (!final) ++open_cases_[c.round];
}

void RobustStudy::offer_result(const storage::CaseResult& result) {
  auto it = case_design_.find(result.case_id);
  if (it == case_design_.end()) return;
  changed();
  Design& d = designs_[it->second];
  d.samples[case_scenario_[result.case_id]] = objectives_of(result.metrics);
  bool& final = final_[result.case_id];
  if (!final) {
    final = true;
    --open_cases_[case_round_[result.case_id]];
  }
}

void RobustStudy::offer_failure(std::int64_t case_id) {
  auto it = case_design_.find(case_id);
  if (it == case_design_.end()) return;
  changed();
  designs_[it->second].failed = true;
  bool& final = final_[case_id];
  if (!final) {
    final = true;
    --open_cases_[case_round_[case_id]];
  }
}

void RobustStudy::apply_decision(int round, const RaceDecision& decision) {
  changed();
  if (static_cast<int>(decisions_.size()) <= round) decisions_.resize(static_cast<std::size_t>(round) + 1);
  decisions_[static_cast<std::size_t>(round)] = decision;
  for (std::int64_t id : decision.stopped) {
    auto it = designs_.find(id);
    if (it != designs_.end()) it->second.in_race = false;
  }
  if (decision.ending != RaceEnding::running) ended_ = decision.ending;
}

bool RobustStudy::decision_due() const {
  if (!races() || ended_) return false;
  if (static_cast<int>(decisions_.size()) > current_round_) return false;
  auto open = open_cases_.find(current_round_);
  return open == open_cases_.end() || open->second == 0;
}

const RobustStudy::Design* RobustStudy::baseline() const {
  for (const auto& [id, d] : designs_)
    if (d.baseline) return &d;
  return nullptr;
}

std::vector<ScenarioSample> RobustStudy::samples_of(const Design& d, std::int64_t below_scenario) const {
  std::vector<ScenarioSample> out;
  for (const auto& [k, j] : d.samples) {
    if (k >= below_scenario) break;
    const double w = static_cast<std::size_t>(k) < plan_.scenarios.size()
                         ? plan_.scenarios[static_cast<std::size_t>(k)].weight
                         : 1.0;
    out.push_back({k, w, j});
  }
  return out;
}

RaceSettings RobustStudy::race_settings() const {
  RaceSettings s;
  if (plan_.race) {
    s.min_scenarios = plan_.race->min_scenarios;
    s.max_scenarios = plan_.race->max_scenarios;
    s.confidence = plan_.race->confidence;
    s.tolerance = plan_.race->tolerance;
    s.budget = plan_.race->budget;
    s.keep_front = plan_.race->keep_front;
  }
  s.rule = rule();
  s.scenarios_per_block = plan_.scenarios_per_block;
  s.seed = plan_.scenario_seed ^ 0xB0075712A9C0FFEEULL;  // the bootstrap's own stream
  return s;
}

RaceState RobustStudy::race_state() const {
  RaceState state;
  state.round = current_round_;
  state.scenarios = decisions_.empty() || current_round_ == 0
                        ? plan_.first_round_scenarios()
                        : decisions_[static_cast<std::size_t>(current_round_ - 1)].next_scenarios;
  for (const auto& [id, d] : designs_) {
    if (d.baseline) {
      state.baseline = samples_of(d, state.scenarios);
      continue;
    }
    RaceDesign r;
    r.id = id;
    r.alive = d.in_race;
    r.failed = d.failed;
    if (d.in_race) r.samples = samples_of(d, state.scenarios);
    state.designs.push_back(std::move(r));
  }
  state.cases_spent = cases_total();
  return state;
}

RaceDecision RobustStudy::decide() const {
  const Design* base = baseline();
  if (base != nullptr && base->failed) {
    RaceDecision d;
    d.ending = RaceEnding::no_candidate;  // nothing can be normalised without the baseline
    return d;
  }
  return decide_round(race_state(), race_settings());
}

std::vector<study::CaseDef> RobustStudy::next_round_cases(const RaceDecision& decision,
                                                          std::int64_t first_id) const {
  if (decision.ending != RaceEnding::running) return {};
  const std::int64_t from = race_state().scenarios;
  std::vector<study::CaseDef> designs;
  if (const Design* base = baseline()) designs.push_back(base->definition);
  for (std::int64_t id : decision.continuing) designs.push_back(designs_.at(id).definition);
  return study::scenario_cases(designs, from, decision.next_scenarios, current_round_ + 1, first_id);
}

std::vector<DesignAggregate> RobustStudy::designs() const {
  if (designs_cache_) return *designs_cache_;
  std::vector<DesignAggregate> out;
  const Design* base = baseline();
  const std::vector<ScenarioSample> base_samples =
      base ? samples_of(*base, std::numeric_limits<std::int64_t>::max()) : std::vector<ScenarioSample>{};
  const AggregateRule r = rule();
  auto add = [&](const Design& d) {
    if (d.samples.empty()) return;
    DesignAggregate a;
    a.design_id = d.id;
    a.baseline = d.baseline;
    const std::vector<ScenarioSample> samples = samples_of(d, std::numeric_limits<std::int64_t>::max());
    a.objectives = summarize(samples, r, plan_.scenarios_per_block);
    a.scenarios_done = static_cast<std::int64_t>(samples.size());
    a.scenarios_planned = d.planned;
    a.failed = d.failed;
    a.in_race = d.in_race;
    const NormEstimate n = scaled_aggregate_norm_se(samples, base_samples, r, plan_.scenarios_per_block);
    a.norm = n.norm;
    a.norm_se = n.se;
    out.push_back(std::move(a));
  };
  if (base) add(*base);
  for (const auto& [id, d] : designs_)
    if (!d.baseline) add(d);
  designs_cache_ = out;
  return out;
}

std::vector<RobustStudy::Change> RobustStudy::change_against_baseline(std::int64_t design_id,
                                                                      double confidence) const {
  const Design* base = baseline();
  auto it = designs_.find(design_id);
  if (base == nullptr || it == designs_.end()) return {};
  const std::vector<ScenarioSample> mine = samples_of(it->second, std::numeric_limits<std::int64_t>::max());
  std::vector<ScenarioSample> reference;
  for (const ScenarioSample& s : mine) {
    auto b = base->samples.find(s.scenario);
    if (b == base->samples.end()) return {};
    reference.push_back({s.scenario, s.weight, b->second});
  }
  const AggregateRule r = rule();
  const auto ratio = [&](const std::vector<ScenarioSample>& a, const std::vector<ScenarioSample>& b) {
    const std::vector<double> x = aggregate(a, r), y = aggregate(b, r);
    std::vector<double> out(x.size());
    for (std::size_t j = 0; j < x.size(); ++j) out[j] = (x[j] / std::abs(y[j]) - 1.0) * 100.0;
    return out;
  };
  const std::vector<double> point = ratio(mine, reference);
  // Leave one block out of both.
  const std::int64_t per_block = std::max<std::int64_t>(1, plan_.scenarios_per_block);
  std::map<std::int64_t, std::vector<std::size_t>> blocks;
  for (std::size_t i = 0; i < mine.size(); ++i) blocks[mine[i].scenario / per_block].push_back(i);
  std::vector<std::vector<double>> leave;  // [block][objective]
  for (const auto& [b, members] : blocks) {
    std::vector<ScenarioSample> a, c;
    for (std::size_t i = 0; i < mine.size(); ++i) {
      if (std::find(members.begin(), members.end(), i) != members.end()) continue;
      a.push_back(mine[i]);
      c.push_back(reference[i]);
    }
    if (!a.empty()) leave.push_back(ratio(a, c));
  }
  const std::size_t g = leave.size();
  const double t = g >= 2 ? student_t_quantile(1.0 - (1.0 - confidence) / 2.0, g - 1) : kNaN;
  std::vector<Change> out;
  for (std::size_t j = 0; j < point.size(); ++j) {
    double se = kNaN;
    if (g >= 2) {
      double mean = 0;
      for (const auto& l : leave) mean += l[j];
      mean /= static_cast<double>(g);
      double ss = 0;
      for (const auto& l : leave) ss += (l[j] - mean) * (l[j] - mean);
      se = std::sqrt(static_cast<double>(g - 1) / static_cast<double>(g) * ss);
    }
    out.push_back({point[j], point[j] - t * se, point[j] + t * se});
  }
  return out;
}

std::vector<double> RobustStudy::baseline_aggregate_over(std::int64_t design_id) const {
  const Design* base = baseline();
  auto it = designs_.find(design_id);
  if (base == nullptr || it == designs_.end()) return {};
  std::vector<ScenarioSample> reference;
  for (const ScenarioSample& s : samples_of(it->second, std::numeric_limits<std::int64_t>::max())) {
    auto b = base->samples.find(s.scenario);
    if (b == base->samples.end()) return {};
    reference.push_back({s.scenario, s.weight, b->second});
  }
  return aggregate(reference, rule());
}

std::vector<std::int64_t> RobustStudy::front() const {
  if (front_cache_) return *front_cache_;
  ParetoArchive archive(objectives_);
  for (const DesignAggregate& a : designs()) {
    if (a.baseline || a.failed || a.scenarios_done < plan_.first_round_scenarios()) continue;
    if (a.objectives.value.size() != objectives_) continue;
    bool finite = true;
    for (double v : a.objectives.value) finite = finite && std::isfinite(v);
    if (finite) archive.insert(a.design_id, a.objectives.value);
  }
  front_cache_ = archive.case_ids();
  return *front_cache_;
}

std::optional<std::int64_t> RobustStudy::selected() const {
  if (races() && !decisions_.empty() && decisions_.back().selected) return decisions_.back().selected;
  const std::vector<std::int64_t> on_front = front();
  std::optional<std::int64_t> best;
  double best_norm = std::numeric_limits<double>::infinity();
  for (const DesignAggregate& a : designs()) {
    if (std::find(on_front.begin(), on_front.end(), a.design_id) == on_front.end()) continue;
    if (std::isfinite(a.norm) && a.norm < best_norm) {
      best_norm = a.norm;
      best = a.design_id;
    }
  }
  return best;
}

std::string decision_to_json(const RaceDecision& d) {
  json out = json::object();
  out["stopped"] = d.stopped;
  out["continuing"] = d.continuing;
  out["next_scenarios"] = d.next_scenarios;
  out["ending"] = to_string(d.ending);
  out["selected"] = d.selected ? json(*d.selected) : json(nullptr);
  out["p_best"] = d.p_best;
  out["resolved"] = d.resolved;
  out["indistinguishable"] = d.indistinguishable;
  out["level"] = d.level;
  json standings = json::array();
  for (const DesignStanding& s : d.standings)
    standings.push_back({s.id, number_or_null(s.norm), number_or_null(s.norm_se), number_or_null(s.diff),
                         number_or_null(s.diff_low), number_or_null(s.diff_high), s.scenarios, s.alive});
  out["standings"] =
      std::move(standings);  // [id, norm, norm_se, diff, diff_low, diff_high, scenarios, alive]
  return out.dump();
}

Expected<RaceDecision> decision_from_json(const std::string& text) {
  const json v = json::parse(text, nullptr, false);
  if (!v.is_object()) return Error{"the race decision is not a JSON object"};
  try {
    RaceDecision d;
    d.stopped = v.at("stopped").get<std::vector<std::int64_t>>();
    d.continuing = v.at("continuing").get<std::vector<std::int64_t>>();
    d.next_scenarios = v.at("next_scenarios").get<std::int64_t>();
    const std::string ending = v.at("ending").get<std::string>();
    bool known = false;
    for (RaceEnding e : {RaceEnding::running, RaceEnding::resolved, RaceEnding::max_reached,
                         RaceEnding::budget_spent, RaceEnding::no_candidate})
      if (ending == to_string(e)) {
        d.ending = e;
        known = true;
      }
    if (!known) return Error{"the race decision has an unknown ending '" + ending + "'"};
    if (!v.at("selected").is_null()) d.selected = v.at("selected").get<std::int64_t>();
    d.p_best = v.at("p_best").get<double>();
    d.resolved = v.at("resolved").get<bool>();
    d.indistinguishable = v.at("indistinguishable").get<std::vector<std::int64_t>>();
    d.level = v.at("level").get<double>();
    for (const json& s : v.at("standings")) {
      DesignStanding st;
      st.id = s.at(0).get<std::int64_t>();
      st.norm = number_of(s.at(1));
      st.norm_se = number_of(s.at(2));
      st.diff = number_of(s.at(3));
      st.diff_low = number_of(s.at(4));
      st.diff_high = number_of(s.at(5));
      st.scenarios = s.at(6).get<std::int64_t>();
      st.alive = s.at(7).get<bool>();
      d.standings.push_back(st);
    }
    return d;
  } catch (const json::exception& e) {
    return Error{std::string("the race decision does not read: ") + e.what()};
  }
}

}  // namespace vivfarm::results
