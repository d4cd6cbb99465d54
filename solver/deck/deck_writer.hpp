// Writing a Deck back out as a MoorDyn v2 deck, and comparing decks.
#pragma once

#include <string>

#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

// A MoorDyn v2 deck that read_deck_text reads back to the same content
// (deck_difference() == ""). Numbers are written in the shortest form that
// reads back to the same double. The SLIDERS section appears only when there
// are sliders, so a deck without them is plain MoorDyn. OPTIONS holds the
// options the deck gave plus any changed from MoorDyn's defaults; options
// the reader ignored (Options::unknown) are not written.
std::string write_deck(const Deck& deck);

// "" when a and b describe the same model; else the first difference, e.g.
// "line_types[1] (bungee).EA: 1000000 vs 2000000". Ignores where records came
// from (SourceLoc, Deck::path), warnings, ignored options and the raw text of
// given options: an option counts as set when given or away from its default.
std::string deck_difference(const Deck& a, const Deck& b);

}  // namespace vivfarm::deck
