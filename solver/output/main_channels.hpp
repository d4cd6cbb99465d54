// The OUTPUTS channels of a deck, resolved against the model into readers of
// the System's last evaluation. Supported (docs/outputs.md):
//   FAIRTEN<n>, ANCHTEN<n>                 |net force| on line n's end B / end A node, N
//   L<n>N<m>{PX,PY,PZ,VX,VY,VZ,FX,FY,FZ,T} line node (also LINE, NA = node 0, NB = node N)
//   L<n>{TENA,TENB}                        |net force| on an end node, N
//   POINT<n>{PX,PY,PZ,VX,VY,VZ}            point position and velocity (also P, C, CON)
//   ROD<n>[N<m>|NA|NB]{PX,PY,PZ,VX,VY,VZ}  rod node; without a node, end A (also R)
// Any other channel the deck reader let through is an Error naming it.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/model/model.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::output {

struct MainChannel {
  std::string name;  // as the deck writes it
  std::string unit;  // MoorDyn v2.7.1's unit word: N, m, m/s
  std::function<double(double t, const physics::System& sys, const physics::StateVec& x)> read;
};

Expected<std::vector<MainChannel>> resolve_main_channels(const deck::Deck& deck, const model::Model& model);

// Velocity (m/s) of point k at the System's last evaluation: the end node of
// an attached line, else the point's own state, else zero for a fixed point.
// An Error for a sliding point no line hangs on (its velocity is not exposed).
using PointVelocityReader = std::function<model::Vec3(const physics::System&, const physics::StateVec&)>;
Expected<PointVelocityReader> point_velocity_reader(const model::Model& model, int point);

}  // namespace vivfarm::output
