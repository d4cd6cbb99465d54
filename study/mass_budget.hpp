// The mass accounting behind the baseline comparison (docs/model-equations.md section 5,
// the paper's section 4.1) and mass matching.
//
// A deck's mass is what moves: every line (mass per length x unstretched
// length), every rod (mass per length x |B - A|) and every Free point's mass.
// Fixed points and body points are held and carry no mass of the model.
// The cable is the lines that are not chords plus the rods (spliced into it).
//
// Mass matching scales the cable's mass per length by one factor f, the same
// for its line types and its rod types, so that the design's total equals the
// baseline's:  f (cable lines + rods) + BNES masses + chords + other points
//            = baseline total.
// The chords (1e-6 kg/m x 0.5 m each in the examples, 3e-6 kg for six) are
// part of the BNES and counted with them: they are removed in the baseline,
// so their mass is taken off the cable like the point masses are.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "study/bnes_layout.hpp"
#include "study/case_overrides.hpp"

namespace vivfarm::study {

struct MassBudget {
  double cable_lines = 0;   // kg, lines that are not chords
  double rods = 0;          // kg, every rod
  double bnes_masses = 0;   // kg, the BNES point masses
  double chords = 0;        // kg, the chord lines
  double other_points = 0;  // kg, Free points that are not BNES masses
  double cable() const { return cable_lines + rods; }
  double total() const { return cable_lines + rods + bnes_masses + chords + other_points; }
};

// `deck_name` is for messages (a line or rod whose type the deck lacks).
Expected<MassBudget> mass_budget(const deck::Deck& deck, const BnesLayout& layout,
                                 const std::string& deck_name);

struct MassMatch {
  double factor = 1;                // -, f applied to the cable's mass per length
  std::vector<Override> overrides;  // new mass_per_length of each cable line type, then rod type
};

// The overrides that bring `design` (a study deck with one case's other
// overrides applied) to `baseline_total` kg. Refused when a chord shares a
// line type with the cable (f would change the chords too) or when the BNES
// outweigh the cable (f <= 0). `context` names the case in messages.
Expected<MassMatch> match_mass(const deck::Deck& design, const BnesLayout& layout, double baseline_total,
                               const std::string& context);

// The override paths mass matching writes (deck/deck_override.hpp spelling).
std::string line_type_mass_path(const std::string& type_name);
std::string rod_type_mass_path(const std::string& type_name);

}  // namespace vivfarm::study
