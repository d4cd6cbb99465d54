// The baseline of a study (docs/model-equations.md section 5): the same deck without its
// BNES masses, chords and sliders. The rods stay, as plain splices of the cable.
#pragma once

#include "solver/deck/deck.hpp"
#include "study/bnes_layout.hpp"

namespace vivfarm::study {

// Removes the layout's points, chord lines and sliders, the line types only
// chords used, and the OUTPUTS channels that name a removed point or line.
// The remaining points and lines are renumbered 1..n in deck order (MoorDyn
// numbers them so), with line ends, sliders and channels following.
deck::Deck make_baseline_deck(const deck::Deck& deck, const BnesLayout& layout);

}  // namespace vivfarm::study
