// Deck overrides: the (path, value) pairs that turn a stored deck into one
// case's deck. Paths are those of deck/deck_override.hpp ("point.3.mass",
// "line_type.bungee1.EA", ...).
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::study {

using Override = std::pair<std::string, double>;  // deck override path, value (field's SI unit)

// Applies the overrides in order; the error names `context` (the case) and the path.
Status apply_overrides(deck::Deck& deck, const std::vector<Override>& overrides, std::string_view context);

}  // namespace vivfarm::study
