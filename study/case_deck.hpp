// A case's deck rebuilt from what the study stores: the deck text the case's
// deck_ref names, read, with the case's overrides applied in order. This is
// what a worker and `vivfarm simulate --case` run.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "study/study_definition.hpp"

namespace vivfarm::study {

Expected<deck::Deck> case_deck(const StudyDefinition& definition, const CaseDef& c);

// The same from the parts a worker receives. `deck_name` names the text in
// messages; `context` names the case ("study p1 case 17").
Expected<deck::Deck> case_deck(std::string_view deck_text, const std::string& deck_name,
                               const std::vector<Override>& overrides, std::string_view context);

// The current a case runs: its scenario's (a robust study's case), else the study's, with a
// name for messages.
struct CaseCurrent {
  const std::string* text = nullptr;
  std::string name;
};
CaseCurrent case_current(const StudyDefinition& definition, const CaseDef& c);

}  // namespace vivfarm::study
