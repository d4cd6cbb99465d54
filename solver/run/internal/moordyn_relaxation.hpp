// MoorDyn v2.7.1's two relaxations as it runs them (RunSettings::moordyn_compat), for
// comparisons with it; vivfarm's own are in initial_condition.cpp. Both leave the state as
// MoorDyn hands it to the run: velocities as the relaxation left them.
#pragma once

#include "solver/deck/deck.hpp"
#include "solver/integrate/scheme.hpp"
#include "solver/physics/system.hpp"
#include "solver/run/initial_condition.hpp"

namespace vivfarm::run {

// Records the relaxation's step; true (and too_long) when TmaxIC takes more than kMaxSteps of it.
inline bool relaxation_too_long(const deck::Options& opt, double dt, RelaxationReport& rep) {
  rep.dt = dt;
  rep.too_long = !(opt.TmaxIC / dt <= kMaxSteps);
  return rep.too_long;
}

// ICgenDynamic 1 (MoorDyn2.cpp, MoorDyn::icLegacy): the run's scheme at dt with the drag
// scaled by CdScaleIC, in blocks of dtIC/100 (dtIC divided by 10 twice), each block's last
// step what is left of it (a floating-point residue, often ~1e-18 s). After a block, each
// line's fairlead tension |T + C| of its end-B segment, from the last evaluation, is
// compared with the nine blocks' before; from the tenth block on it stops when every ratio
// is within threshIC of 1. The current at the relaxation's own time.
void relax_dynamic_moordyn(physics::System& sys, const deck::Options& opt, double dt, double rms_memory,
                           integrate::Scheme scheme, physics::StateVec& x, RelaxationReport& rep);

// ICgenDynamic 0 (MoorDyn2.cpp, MoorDyn::icStationary; Time.cpp, StationaryScheme): a
// pseudo-time iteration in which velocities never change. Each step takes the accelerations
// a at the state (current at t = 0, no lift, drag unscaled), the error E = sum |a| over line
// internal nodes, free points and rods, and moves the positions by dt' (dt/2) a, with
// dt' = b dt, b a booster that grows by 1.01 while E falls and shrinks by 1.01 when it rises
// (the state then first goes half way back to the previous one and is evaluated again), b
// within [0.1, 50], and dt' no longer than CFL (L/N) / (dt E / 2) on any line, CFL =
// min(1, the largest dt / (2 pi (L/N) sqrt(w/EA)) over lines). In blocks of dtIC (the last
// step of each what is left of it); after each it stops when E is below threshIC times the
// first step's, or has changed by less than threshIC relative since the block before, or
// at TmaxIC. Rods move their centre and axis (MoorDyn: end A and the quaternion).
void relax_static_moordyn(physics::System& sys, const deck::Options& opt, double dt, physics::StateVec& x,
                          RelaxationReport& rep);

}  // namespace vivfarm::run
