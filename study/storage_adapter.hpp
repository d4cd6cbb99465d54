// Between a study and its database records (storage/study_records.hpp): the
// definition and cases as StudyDb stores them, and back. Header-only, so that
// vivfarm_study does not depend on vivfarm_storage; a program that links both
// (the CLI, the coordinator) includes it.
#pragma once

#include <string>
#include <vector>

#include "base/expected.hpp"
#include "storage/study_records.hpp"
#include "study/case_deck.hpp"
#include "study/case_json.hpp"
#include "study/spec_reader.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::study {

inline storage::StudyDefinition to_storage(const StudyDefinition& d) {
  storage::StudyDefinition out;
  out.spec_text = d.spec_text;
  out.spec_name = d.spec_name;
  out.seed = d.seed;
  out.deck_text = d.deck_text;
  out.baseline_deck_text = d.baseline_deck_text;
  out.current_text = d.current_text;
  out.current_kind = d.current_kind;
  out.settings_json = settings_to_json(d.settings);
  out.variable_names = d.variable_names;
  out.objective_names = d.objective_names;
  return out;
}

inline storage::CaseDefinition to_storage(const CaseDef& c) {
  storage::CaseDefinition out;
  out.id = c.id;
  out.is_baseline = c.is_baseline();
  out.design_json = design_to_json(c.design);
  out.overrides_json = overrides_to_json(c.overrides);
  return out;
}

inline std::vector<storage::CaseDefinition> to_storage(const std::vector<CaseDef>& cases) {
  std::vector<storage::CaseDefinition> out;
  out.reserve(cases.size());
  for (const CaseDef& c : cases) out.push_back(to_storage(c));
  return out;
}

// The record does not keep the study's name or the deck's file name: the name
// is read again from the stored spec text, the deck is named after the spec.
inline Expected<StudyDefinition> from_storage(const storage::StudyDefinition& d) {
  auto settings = settings_from_json(d.settings_json);
  if (!settings) return Error{"study " + d.spec_name + ": " + settings.error().message};
  StudyDefinition out;
  auto spec = parse_study_spec(d.spec_text, d.spec_name);
  out.name = spec ? spec->name : d.spec_name;
  out.spec_text = d.spec_text;
  out.spec_name = d.spec_name;
  out.seed = d.seed;
  out.deck_text = d.deck_text;
  out.deck_name = "deck of " + (spec ? spec->deck + " (study " + out.name + ")" : d.spec_name);
  out.baseline_deck_text = d.baseline_deck_text;
  out.current_text = d.current_text;
  out.current_name = "current of study " + out.name;
  out.current_kind = d.current_kind;
  out.settings = *settings;
  out.variable_names = d.variable_names;
  out.objective_names = d.objective_names.empty() ? objective_names() : d.objective_names;
  return out;
}

inline Expected<CaseDef> from_storage(const storage::CaseDefinition& c) {
  const std::string where = "case " + std::to_string(c.id);
  auto design = design_from_json(c.design_json);
  if (!design) return Error{where + ": " + design.error().message};
  auto overrides = overrides_from_json(c.overrides_json);
  if (!overrides) return Error{where + ": " + overrides.error().message};
  CaseDef out;
  out.id = c.id;
  out.design = std::move(*design);
  out.overrides = std::move(*overrides);
  out.deck_ref = c.is_baseline ? kDeckRefBaseline : kDeckRefDesign;
  return out;
}

}  // namespace vivfarm::study
