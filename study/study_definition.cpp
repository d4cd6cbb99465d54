#include "study/study_definition.hpp"

#include "study/spec_reader.hpp"

namespace vivfarm::study {

std::vector<std::string> objective_names(std::size_t sensors) {
  std::vector<std::string> names{"abs_E_drag", "abs_E_VIV"};
  for (std::size_t k = 1; k <= sensors; ++k) names.push_back("P2P" + std::to_string(k));
  return names;
}

void name_stored_definition(StudyDefinition& d) {
  auto spec = parse_study_spec(d.spec_text, d.spec_name);
  d.name = spec ? spec->name : d.spec_name;
  d.deck_name = "deck of " + (spec ? spec->deck + " (study " + d.name + ")" : d.spec_name);
  d.current_name = "current of study " + d.name;
}

}  // namespace vivfarm::study
