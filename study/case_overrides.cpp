#include "study/case_overrides.hpp"

#include "solver/deck/deck_override.hpp"

namespace vivfarm::study {

Status apply_overrides(deck::Deck& deck, const std::vector<Override>& overrides, std::string_view context) {
  for (const auto& [path, value] : overrides) {
    Status applied = deck::apply_override(deck, path, value);
    if (!applied) {
      return Error{std::string(context) + ": override '" + path + "': " + applied.error().message};
    }
  }
  return ok_status();
}

}  // namespace vivfarm::study
