// The stages of Carpenter and Kennedy's lsrk54 (low_storage_rk.cpp), for the
// steppers built on it.
#pragma once

#include "solver/integrate/stepper.hpp"

namespace vivfarm::integrate {

// Advances x by one lsrk54 step of h from t, with `first` for the step's first
// evaluation and `later` for the others; f and dy are work registers. Returns
// the cable y-power of the first evaluation.
physics::CablePower lsrk54_stages(physics::System& sys, double t, double h, physics::StateVec& x,
                                  const physics::EvalOptions& first, const physics::EvalOptions& later,
                                  physics::StateVec& f, physics::StateVec& dy);

// How far lsrk54 is stable along the ray arg(h lambda) = angle (rad, in [pi/2, pi]):
// the first r at which |R(r e^{i angle})| exceeds 1, R its stability polynomial
// (from the scheme's coefficients; 4.6567 at pi, 3.3407 at pi/2). Resolved to 1e-4.
double lsrk54_stability_radius(double angle);

}  // namespace vivfarm::integrate
