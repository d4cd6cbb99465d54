// "lsrk54-damp": lsrk54 with the axial damping of fixed-ended lines split off
// and applied implicitly (damping_split.cpp).
#pragma once

#include <vector>

#include "solver/integrate/stepper.hpp"
#include "solver/model/model.hpp"

namespace vivfarm::integrate {

std::unique_ptr<Stepper> make_lsrk54_damp(StepSettings s);

// Per line: 1 where lsrk54-damp splits its axial damping off (BA != 0, more than
// one segment, both ends fixed).
std::vector<char> damping_split_lines(const model::Model& m);

// Bound on the lines' elastic axial modes once taut, 2 sqrt(EA / (l m_ax)) with
// m_ax the internal node's axial mass (its own and the tangential added mass),
// 1/s. A slack start hides them from the Jacobian at t = 0.
double axial_mode_bound(const model::Model& m);

}  // namespace vivfarm::integrate
