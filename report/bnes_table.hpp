// A design's BNES as the paper tabulates them (its Tables 1, 2 and A.1): per device, top to
// bottom, its depth, mass, chord stiffness k (the chords' EA), damping d (their BA) and the
// chords' initial inclination phi0, all read from the deck the design runs.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::report {

struct BnesRow {
  int number = 0;              // 1 the top device, counting down the cable
  int point_id = 0;            // the mass's deck point
  std::string chord_type;      // the chords' line type ("" when they differ)
  double depth_m = 0;          // m, z of the rod's centre at t = 0 (the mass's z when it has no rod)
  double mass_kg = 0;          // kg
  double ea_n = 0;             // N, the chords' EA (the first chord's when they differ)
  double ba_ns = 0;            // N s, the chords' BA (negative: a damping ratio, as the deck says)
  double phi0_deg = 0;         // deg, the chords' mean angle to the rod axis at t = 0
  bool chords_differ = false;  // the device's chords are not all of one type
};

// The devices of `deck`: the BNES masses the study found (`explicit_points` as its spec's
// `bnes` list gives them, unset to detect them), ordered by depth, top first.
Expected<std::vector<BnesRow>> bnes_table(const deck::Deck& deck,
                                          const std::optional<std::vector<int>>& explicit_points,
                                          const std::string& deck_name);

}  // namespace vivfarm::report
