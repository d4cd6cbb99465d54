#include "study/case_deck.hpp"

#include "solver/deck/deck_reader.hpp"

namespace vivfarm::study {

Expected<deck::Deck> case_deck(std::string_view deck_text, const std::string& deck_name,
                               const std::vector<Override>& overrides, std::string_view context) {
  auto deck = deck::read_deck_text(deck_text, deck_name);
  if (!deck) return Error{std::string(context) + ": " + deck.error().message};
  if (auto applied = apply_overrides(*deck, overrides, context); !applied) {
    return applied.error();
  }
  return deck;
}

Expected<deck::Deck> case_deck(const StudyDefinition& definition, const CaseDef& c) {
  const bool baseline = c.is_baseline();
  if (!baseline && c.deck_ref != kDeckRefDesign) {
    return Error{"study " + definition.name + " case " + std::to_string(c.id) + ": unknown deck_ref '" +
                 c.deck_ref + "' (baseline or design)"};
  }
  const std::string name = baseline ? definition.deck_name + " (baseline)" : definition.deck_name;
  return case_deck(baseline ? definition.baseline_deck_text : definition.deck_text, name, c.overrides,
                   "study " + definition.name + " case " + std::to_string(c.id));
}

CaseCurrent case_current(const StudyDefinition& definition, const CaseDef& c) {
  if (definition.robust && c.scenario && *c.scenario >= 0 &&
      static_cast<std::size_t>(*c.scenario) < definition.robust->scenarios.size()) {
    const Scenario& s = definition.robust->scenarios[static_cast<std::size_t>(*c.scenario)];
    return {&s.current_text, "scenario " + std::to_string(s.index) + " of study " + definition.name + " (" +
                                 s.source_name + ")"};
  }
  return {&definition.current_text, definition.current_name};
}

}  // namespace vivfarm::study
