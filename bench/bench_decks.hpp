// The benchmarks' decks: the example BNES deck with other chords and masses.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include "deck/deck.hpp"
#include "deck/deck_override.hpp"

namespace vivfarm::bench {

// The paper's design space on cable_bnes3.dat: chord k+1's EA (BA = max(EA/1e6, 300),
// the paper's rule) and, when given, mass k+1 (points 3-5).
inline deck::Deck with_chords(deck::Deck d, const std::vector<double>& mass, const std::vector<double>& ea) {
  for (int k = 0; k < 3; ++k) {
    const std::string t = "line_type.bungee" + std::to_string(k + 1);
    (void)deck::apply_override(d, t + ".EA", ea[static_cast<size_t>(k)]);
    (void)deck::apply_override(d, t + ".BA", std::max(ea[static_cast<size_t>(k)] / 1e6, 300.0));
    if (!mass.empty())
      (void)deck::apply_override(d, "point." + std::to_string(k + 3) + ".mass", mass[static_cast<size_t>(k)]);
  }
  return d;
}

}  // namespace vivfarm::bench
