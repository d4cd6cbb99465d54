// The benchmarks' decks: the example BNES deck with other chords and masses.
#pragma once

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <vector>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"

namespace vivfarm::bench {

// The paper's design space on cable_bnes3.dat: chord k+1's EA (BA = max(EA/1e6, 300),
// the paper's rule) and, when given, mass k+1 (points 3-5).
// A deck without those line types or points is a broken benchmark: it stops there.
inline deck::Deck with_chords(deck::Deck d, const std::vector<double>& mass, const std::vector<double>& ea) {
  const auto set = [&d](const std::string& path, double value) {
    if (const auto st = deck::apply_override(d, path, value); !st) {
      std::fprintf(stderr, "benchmark deck: %s\n", st.error().message.c_str());
      std::exit(2);
    }
  };
  for (int k = 0; k < 3; ++k) {
    const std::string t = "line_type.bungee" + std::to_string(k + 1);
    set(t + ".EA", ea[static_cast<size_t>(k)]);
    set(t + ".BA", std::max(ea[static_cast<size_t>(k)] / 1e6, 300.0));
    if (!mass.empty()) set("point." + std::to_string(k + 3) + ".mass", mass[static_cast<size_t>(k)]);
  }
  return d;
}

// The example decks of one current profile: the bare cable, the BNES deck and
// the current found beside them. Prints why and returns nothing when one is unreadable.
struct ExampleDecks {
  deck::Deck base, bnes;
  current::CurrentField current;
};

inline std::optional<ExampleDecks> read_example_decks(const std::string& dir) {
  auto base = deck::read_deck_file(dir + "/cable_baseline.dat");
  auto bnes = deck::read_deck_file(dir + "/cable_bnes3.dat");
  if (!base || !bnes) {
    std::fprintf(stderr, "cannot read decks in %s\n", dir.c_str());
    return std::nullopt;
  }
  auto cur = current::read_deck_current(*base);
  if (!cur) {
    std::fprintf(stderr, "%s\n", cur.error().message.c_str());
    return std::nullopt;
  }
  return ExampleDecks{std::move(*base), std::move(*bnes), std::move(*cur)};
}

}  // namespace vivfarm::bench
