#include "study/study_compare.hpp"

#include "solver/deck/deck_override.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::study {
namespace {

std::vector<Override> canonical(std::vector<Override> overrides) {
  for (auto& [path, value] : overrides) path = deck::canonical_path(path);
  return overrides;
}

bool same_case(const CaseDef& a, const CaseDef& b) {
  return a.id == b.id && a.is_baseline() == b.is_baseline() && a.design == b.design &&
         (a.overrides == b.overrides || canonical(a.overrides) == canonical(b.overrides));
}

}  // namespace

std::string study_difference(const StudyDefinition& stored, const std::vector<CaseDef>& stored_cases,
                             const Study& rebuilt) {
  const StudyDefinition& now = rebuilt.definition;
  std::vector<std::string> parts;
  if (stored.seed != now.seed) parts.push_back("the seed");
  if (stored.deck_text != now.deck_text) parts.push_back("the study deck");
  if (stored.baseline_deck_text != now.baseline_deck_text) parts.push_back("the baseline deck");
  if (stored.current_text != now.current_text || stored.current_kind != now.current_kind)
    parts.push_back("the current");
  if (settings_to_json(stored.settings) != settings_to_json(now.settings))
    parts.push_back("the simulation settings");
  if (stored.variable_names != now.variable_names) parts.push_back("the design variables");
  if (stored.objective_names != now.objective_names) parts.push_back("the objectives");
  // The spec defines the first round; a race's later rounds come from stored results.
  std::vector<const CaseDef*> first_round;
  for (const CaseDef& c : stored_cases)
    if (c.round == 0) first_round.push_back(&c);
  bool same_cases = first_round.size() == rebuilt.cases.size();
  for (std::size_t k = 0; same_cases && k < first_round.size(); ++k) {
    same_cases = same_case(*first_round[k], rebuilt.cases[k]);
  }
  if (!same_cases) parts.push_back("the cases");
  std::string out;
  for (std::size_t k = 0; k < parts.size(); ++k)
    out += (k == 0 ? "" : k + 1 == parts.size() ? " and " : ", ") + parts[k];
  return out;
}

}  // namespace vivfarm::study
