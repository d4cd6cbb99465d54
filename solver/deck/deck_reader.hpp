// Reading MoorDyn v2 decks (and vivfarm's SLIDERS extension) into a Deck.
// What is read, the aliases accepted and the checks made: docs/deck-format.md.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

// Deck::path is set to `path`; messages name the file as `path` is written.
Expected<Deck> read_deck_file(const std::filesystem::path& path);

// `name` stands for the file in messages and SourceLocs; Deck::path stays empty.
Expected<Deck> read_deck_text(std::string_view text, const std::string& name);

}  // namespace vivfarm::deck
