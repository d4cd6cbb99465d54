#include "study/robust_plan.hpp"

#include <nlohmann/json.hpp>

#include "base/text_file.hpp"

namespace vivfarm::study {
namespace {

using nlohmann::json;

std::int64_t whole_blocks(std::int64_t n, std::int64_t per_block) {
  return (n + per_block - 1) / per_block * per_block;
}

}  // namespace

std::int64_t RobustPlan::first_round_scenarios() const {
  return whole_blocks(race ? race->min_scenarios : count, scenarios_per_block);
}

Expected<RobustPlan> plan_robust(const StudySpec& spec, const std::filesystem::path& spec_dir,
                                 const StudyDefinition& def) {
  const ScenarioSpec& s = *spec.scenarios;
  std::vector<ScenarioSource> sources{{def.current_name, def.current_text, s.current_weight}};
  for (const ExtraCurrent& extra : s.currents) {
    const std::filesystem::path path = (spec_dir / extra.file).lexically_normal();
    auto text = read_text_file(path, "current file");
    if (!text) return Error{extra.loc.where() + ": [[scenarios.current]] file: " + text.error().message};
    sources.push_back({path.string(), std::move(*text), extra.weight});
  }
  RobustPlan plan;
  plan.aggregate = s.aggregate;
  plan.cvar_level = s.cvar_level;
  plan.count = s.count;
  plan.race = s.race;
  plan.scenarios_per_block = static_cast<std::int64_t>(sources.size());
  plan.scenario_seed = scenario_seed(s, def.seed);
  const std::int64_t all = whole_blocks(s.race ? s.race->max_scenarios : s.count, plan.scenarios_per_block);
  auto scenarios = make_scenarios(s, plan.scenario_seed, sources, def.current_kind, all);
  if (!scenarios) return Error{s.loc.where() + ": [scenarios]: " + scenarios.error().message};
  plan.scenarios = std::move(*scenarios);
  return plan;
}

std::vector<CaseDef> scenario_cases(const std::vector<CaseDef>& designs, std::int64_t from, std::int64_t to,
                                    int round, std::int64_t first_id) {
  std::vector<CaseDef> out;
  out.reserve(designs.size() * static_cast<std::size_t>(std::max<std::int64_t>(0, to - from)));
  std::int64_t id = first_id;
  for (const CaseDef& d : designs) {
    for (std::int64_t k = from; k < to; ++k) {
      CaseDef c = d;
      c.id = id++;
      c.design_id = d.design_id;
      c.scenario = k;
      c.round = round;
      out.push_back(std::move(c));
    }
  }
  return out;
}

std::string robust_plan_to_json(const RobustPlan& p) {
  json out = json::object();
  out["aggregate"] = p.aggregate;
  out["cvar_level"] = p.cvar_level;
  out["count"] = p.count;
  if (p.race) {
    out["race"] = {{"min", p.race->min_scenarios},     {"max", p.race->max_scenarios},
                   {"confidence", p.race->confidence}, {"tolerance", p.race->tolerance},
                   {"budget", p.race->budget},         {"front", p.race->keep_front}};
  } else {
    out["race"] = nullptr;
  }
  out["scenarios_per_block"] = p.scenarios_per_block;
  out["scenario_seed"] = p.scenario_seed;
  return out.dump();
}

Expected<RobustPlan> robust_plan_from_json(std::string_view text) {
  const json v = json::parse(text, nullptr, false);
  const auto bad = [] {
    return Error{
        "robust plan: expected {aggregate, cvar_level, count, race, scenarios_per_block, scenario_seed}"};
  };
  if (!v.is_object()) return bad();
  try {
    RobustPlan p;
    p.aggregate = v.at("aggregate").get<std::string>();
    p.cvar_level = v.at("cvar_level").get<double>();
    p.count = v.at("count").get<std::int64_t>();
    if (!v.at("race").is_null()) {
      const json& r = v.at("race");
      RaceSpec race;
      race.min_scenarios = r.at("min").get<std::int64_t>();
      race.max_scenarios = r.at("max").get<std::int64_t>();
      race.confidence = r.at("confidence").get<double>();
      race.tolerance = r.at("tolerance").get<double>();
      race.budget = r.at("budget").get<std::int64_t>();
      race.keep_front = r.at("front").get<bool>();
      p.race = race;
    }
    p.scenarios_per_block = v.at("scenarios_per_block").get<std::int64_t>();
    p.scenario_seed = v.at("scenario_seed").get<std::uint64_t>();
    if (p.scenarios_per_block < 1) return bad();
    return p;
  } catch (const json::exception&) {
    return bad();
  }
}

}  // namespace vivfarm::study
