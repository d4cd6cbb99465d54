// The state at t = 0, as MoorDyn makes it: with TmaxIC = 0 the deck's geometry
// at rest; otherwise a relaxation in the current at t = 0 with VIV off, for at
// most TmaxIC s of pseudo-time. ICgenDynamic 1: a dynamic relaxation with drag
// scaled by CdScaleIC, stopped when every line-end tension has changed by less
// than threshIC (relative) over three checks dtIC apart, stepped at dtM.
// ICgenDynamic 0 (the default, MoorDyn's stationary solver): the static
// equilibrium by kinetic damping, stepped by RK4 at dtM (by the auto scheme at
// its own step when the deck gives no dtM), stopped when the RMS acceleration
// at rest has fallen to threshIC times the starting state's (or g's, if less).
// Lines start on their catenaries (physics::System::initial_state); a deck's fileIC is
// loaded over that start, whatever TmaxIC, as MoorDyn loads it.
// Which step: the run's step plan (step_plan.hpp, RelaxationStep).
#pragma once

#include <string>

#include "solver/deck/deck.hpp"
#include "solver/integrate/scheme.hpp"
#include "solver/physics/system.hpp"
#include "solver/run/step_plan.hpp"

namespace vivfarm::run {

// What else a start may need. deck: for fileIC (the deck's folder, and its objects in the
// order the file lists them); without it fileIC is not read. moordyn: MoorDyn v2.7.1's
// relaxations as it runs them (RunSettings::moordyn_compat): its stationary iteration and
// stopping rule for ICgenDynamic 0; for ICgenDynamic 1 its dynamic relaxation at `scheme`,
// checked every dtIC/100 against the nine checks before, the velocities kept; the VIV
// model's previous accelerations those of the relaxation's last evaluation.
struct StartOptions {
  const deck::Deck* deck = nullptr;
  integrate::Scheme scheme = integrate::Scheme::Rk2;
  bool moordyn = false;
};

struct RelaxationReport {
  bool relaxed = false;     // a relaxation ran
  bool stationary = false;  // ICgenDynamic 0: the static solver
  bool converged = false;
  bool diverged = false;        // the state became non-finite; the run starts from it and reports it
  double t_used = 0;            // s of relaxation
  double dt = 0;                // s, the relaxation's step
  double initial_residual = 0;  // static solver: RMS acceleration at rest of the start, m/s^2
  double residual = 0;          // static solver: the same when it stopped
  bool too_long = false;        // TmaxIC / dt is more than kMaxSteps: not run (the run refuses it)
  bool moordyn = false;         // MoorDyn's relaxation; static: residual is its summed |a|, m/s^2
  std::string file_error;       // fileIC could not be loaded: the run is refused with this
};

RelaxationReport make_initial_state(physics::System& sys, const deck::Options& opt,
                                    const RelaxationStep& step, double rms_memory, physics::StateVec& x,
                                    const StartOptions& start = {});

}  // namespace vivfarm::run
