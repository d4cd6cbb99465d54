// Reading MoorDyn-C's current files.
//   kind 1, current_profile.txt: lines 1-3 ignored; then rows `z ux [uy [uz]]`.
//   kind 2, current_profile_dynamic.txt: lines 1-4 ignored; line 5 the z levels;
//     line 6 ignored; then rows `t ux(z1..zn) [uy(z1..zn) [uz(z1..zn)]]`.
// Units: z in m (up, 0 at the surface), t in s, velocities in m/s. Omitted
// components are zero, as in MoorDyn; z and t must be strictly ascending and
// every row the same width.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "base/expected.hpp"
#include "solver/current/current_field.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::current {

Expected<CurrentField> read_current_file(const std::filesystem::path& path, int kind);
// `name` stands for the file in messages.
Expected<CurrentField> read_current_text(std::string_view content, int kind, const std::string& name);

// The file MoorDyn reads for the deck's Currents option, in the deck's folder:
// current_profile.txt (1) or current_profile_dynamic.txt (2); empty for 0.
std::filesystem::path default_current_path(const deck::Deck& deck);

// The deck's current: still water for Currents 0, else `file` if given, or the
// default file beside the deck.
Expected<CurrentField> read_deck_current(const deck::Deck& deck, const std::filesystem::path& file = {});

}  // namespace vivfarm::current

namespace vivfarm::deck {
// The same functions, spelled from the deck's side.
using current::default_current_path;
using current::read_current_file;
using current::read_current_text;
using current::read_deck_current;
}  // namespace vivfarm::deck
