// Where the BNES devices of a deck are (docs/model-equations.md section 3): each is a
// free point mass, the chords that tie it to the ends of a rod spliced into the
// cable, and the sliders that bind it to that rod. The baseline deck removes
// all three; mass matching needs to tell them from the cable.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::study {

struct BnesDevice {
  int point_id = 0;              // the mass
  std::vector<int> chord_lines;  // line ids, deck order
  std::set<int> rods;            // rods the chords reach
  std::vector<int> sliders;      // slider ids that bind the point
};

struct BnesLayout {
  std::vector<BnesDevice> devices;         // by point id, deck order
  std::set<int> points;                    // BNES point ids
  std::set<int> chord_lines;               // line ids of every chord
  std::set<int> sliders;                   // slider ids of every BNES slider
  std::set<std::string> chord_line_types;  // line types only chords use
  std::set<std::string> cable_line_types;  // line types of the other lines

  bool is_chord(int line_id) const { return chord_lines.count(line_id) > 0; }
};

// Finds the BNES masses: a Free point whose attached lines are all one-segment
// chords ending at rod ends (R<n>A / R<n>B). With `explicit_points`, only those
// points count, and each must have that shape. `deck_name` is for messages.
Expected<BnesLayout> find_bnes(const deck::Deck& deck, const std::optional<std::vector<int>>& explicit_points,
                               const std::string& deck_name);

}  // namespace vivfarm::study
