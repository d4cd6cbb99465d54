// The state at t = 0, as MoorDyn makes it: with TmaxIC = 0 the deck's geometry
// at rest; otherwise a dynamic relaxation in the current at t = 0 with VIV off
// and drag scaled by CdScaleIC, stopped when every line-end tension has
// changed by less than threshIC (relative) over three checks dtIC apart.
#pragma once

#include "deck/deck.hpp"
#include "physics/system.hpp"

namespace vivfarm::solver {

struct RelaxationReport {
  bool relaxed = false;     // a relaxation ran
  bool converged = false;
  double t_used = 0;        // s of relaxation
};

RelaxationReport make_initial_state(physics::System& sys, const deck::Options& opt, double dt,
                                    double rms_memory, physics::StateVec& x);

}  // namespace vivfarm::solver
