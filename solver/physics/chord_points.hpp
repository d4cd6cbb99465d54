// BNES masses on chords without a slider (MoorDyn's model: a free point and
// one-segment lines to the ends of a rod). Tension-only chords at their natural
// length, as at t = 0, do not show in a Jacobian there, yet once taut their
// modes (EA up to 1e10 N on a 3-5 kg mass) are the fastest of the system; the
// auto step accounts for them from this bound (integrate/auto_scheme.hpp).
#pragma once

#include <vector>

#include "solver/model/model.hpp"

namespace vivfarm::physics {

struct ChordPoint {
  int point = 0;    // index into Model::points
  double rate = 0;  // 1/s, bound on |lambda| of the point's own modes, all chords taut
};

// Free points with mass, without a slider, whose every line is a one-segment
// line without bending (a chord).
std::vector<ChordPoint> find_chord_points(const model::Model& m);

}  // namespace vivfarm::physics
