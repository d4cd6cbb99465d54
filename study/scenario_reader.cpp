#include <cmath>

#include "study/internal/scenario_reader.hpp"

namespace vivfarm::study::spec_detail {
namespace {

Perturbation read_perturbation(SpecTable& scenarios, const char* key, const std::string& source,
                               const char* unit) {
  Perturbation p;
  const toml::table* table = scenarios.subtable(key);
  if (!table) return p;
  SpecTable t(*table, source, std::string("[scenarios.") + key + "]");
  p.on = true;
  p.loc = t.loc();
  const std::string d = t.string("distribution", std::string("normal"));
  if (d == "normal") {
    p.distribution = Distribution::normal;
  } else if (d == "uniform") {
    p.distribution = Distribution::uniform;
  } else {
    t.fail("distribution", "expected \"normal\" or \"uniform\", got \"" + d + "\"");
  }
  p.spread = t.number("spread");
  if (!(p.spread > 0) || !std::isfinite(p.spread))
    t.fail("spread", std::string("must be a number > 0 (") + unit + ")");
  t.reject_unknown_keys();
  return p;
}

RaceSpec read_race(const toml::table& table, const std::string& source) {
  SpecTable t(table, source, "[scenarios.race]");
  RaceSpec r;
  r.loc = t.loc();
  r.min_scenarios = t.integer("min", r.min_scenarios);
  r.max_scenarios = t.integer("max", r.max_scenarios);
  if (r.min_scenarios < 2) t.fail("min", "must be at least 2 (a spread needs two scenarios)");
  if (r.max_scenarios < r.min_scenarios) t.fail("max", "must be at least min");
  if (r.max_scenarios > 4096) t.fail("max", "must be at most 4096");
  r.confidence = t.number("confidence", r.confidence);
  if (!(r.confidence > 0.5 && r.confidence < 1))
    t.fail("confidence", "must lie between 0.5 and 1 (0.95: 95 %)");
  r.tolerance = t.number("tolerance", r.tolerance);
  if (!(r.tolerance >= 0 && r.tolerance < 1))
    t.fail("tolerance", "must lie in [0, 1) (0.01: 1 % of the best norm)");
  r.budget = t.integer("budget", 0);
  if (r.budget < 0) t.fail("budget", "must be >= 0 cases (0: no limit)");
  r.keep_front = t.boolean("front", false);
  t.reject_unknown_keys();
  return r;
}

}  // namespace

void read_scenarios(SpecTable& top, StudySpec& spec, const std::string& source) {
  const toml::table* table = top.subtable("scenarios");
  if (!table) return;
  SpecTable t(*table, source, "[scenarios]");
  ScenarioSpec s;
  s.loc = t.loc();
  if (t.has("seed")) {
    const std::int64_t seed = t.integer("seed");
    if (seed < 0) t.fail("seed", "must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  s.current_weight = t.number("current_weight", 1.0);
  if (!(s.current_weight > 0) || !std::isfinite(s.current_weight))
    t.fail("current_weight", "must be a number > 0");
  s.scale = read_perturbation(t, "scale", source, "a fraction of the field: 1e-4 scales it by 1 +- 1e-4");
  s.time_shift = read_perturbation(t, "time_shift", source, "s");
  s.shear = read_perturbation(t, "shear", source, "a fraction of the field across the profile's depth");
  if (const toml::array* currents = t.array("current")) {
    for (const toml::node& node : *currents) {
      const toml::table* c = node.as_table();
      if (!c) t.fail("current", "expected [[scenarios.current]] tables with file and weight");
      SpecTable ct(*c, source, "[[scenarios.current]]");
      ExtraCurrent extra;
      extra.loc = ct.loc();
      extra.file = ct.string("file");
      if (extra.file.empty()) ct.fail("file", "expected a current file's path");
      extra.weight = ct.number("weight", 1.0);
      if (!(extra.weight > 0) || !std::isfinite(extra.weight)) ct.fail("weight", "must be a number > 0");
      ct.reject_unknown_keys();
      s.currents.push_back(extra);
    }
  }
  s.aggregate = t.string("aggregate", std::string("mean"));
  if (s.aggregate != "mean" && s.aggregate != "worst" && s.aggregate != "cvar")
    t.fail("aggregate", "expected \"mean\", \"worst\" or \"cvar\", got \"" + s.aggregate + "\"");
  if (t.has("cvar_level")) {
    if (s.aggregate != "cvar") t.fail("cvar_level", "is for aggregate = \"cvar\" only");
    s.cvar_level = t.number("cvar_level");
    if (!(s.cvar_level >= 0 && s.cvar_level < 1))
      t.fail("cvar_level", "must lie in [0, 1) (0.9: the worst 10 %)");
  }
  if (const toml::table* race = t.subtable("race")) s.race = read_race(*race, source);
  if (t.has("count")) {
    if (s.race) t.fail("count", "is for a study without [scenarios.race] (the race sets min and max)");
    s.count = t.integer("count");
    if (s.count < 1 || s.count > 4096) t.fail("count", "must be 1 to 4096 scenarios");
  } else if (!s.race) {
    t.fail("count", "is required without [scenarios.race]: how many scenarios every design runs");
  }
  if (!s.scale.on && !s.time_shift.on && !s.shear.on && s.currents.empty())
    t.fail("",
           "names no perturbation (scale, time_shift, shear) and no [[scenarios.current]]: every scenario "
           "would be the study's own current, the same run");
  t.reject_unknown_keys();
  spec.scenarios = std::move(s);
}

}  // namespace vivfarm::study::spec_detail
