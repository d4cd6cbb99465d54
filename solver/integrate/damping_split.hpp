// "lsrk54-damp": lsrk54 with the axial damping of fixed-ended lines split off
// and applied implicitly (damping_split.cpp).
#pragma once

#include "integrate/stepper.hpp"

namespace vivfarm::integrate {

std::unique_ptr<Stepper> make_lsrk54_damp(StepSettings s);

}  // namespace vivfarm::integrate
