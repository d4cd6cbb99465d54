// Slider reference directions as the SLIDERS section writes them.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

// "x", "-y", "+z" (case-insensitive) or "a,b,c"; nullopt if malformed or zero.
std::optional<Vec3> parse_ref_dir(std::string_view word);
// "y", "-x" for unit axes, else "a,b,c" with round-trip digits.
std::string ref_dir_word(const Vec3& d);

}  // namespace vivfarm::deck
