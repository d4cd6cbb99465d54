// Static equilibrium by kinetic damping (Cundall's dynamic relaxation): step
// the undamped dynamics and zero every velocity each time the kinetic energy
// passes a peak. The rest state it reaches is the one where every node's net
// force vanishes, whatever path led there, so statics can be checked on a
// model that has no damping of its own.
#pragma once

#include <algorithm>

#include "verify_support.hpp"

namespace vivfarm::verify {

struct RelaxResult {
  double t = 0;              // s, pseudo-time used
  double max_residual = 0;   // m/s^2, largest acceleration of any free scalar at the end
  bool converged = false;
};

// Relaxes x until the largest acceleration of the state, at rest, is below
// `acc_tol` (m/s^2), checked every `check_every` steps, or until t_max.
inline RelaxResult relax(physics::System& sys, StateVec& x, double dt, double t_max,
                         double acc_tol, int check_every = 200) {
  const auto& m = sys.model();
  auto rk4 = stepper("rk4", dt);
  RelaxResult res;
  double ke_prev = 0;
  StateVec dx;
  const auto residual = [&] {
    StateVec rest = x;
    rest.segment(m.n_pos, m.n_pos).setZero();
    sys.derivative(res.t, rest, dx, {});
    return m.n_pos > 0 ? dx.segment(m.n_pos, m.n_pos).cwiseAbs().maxCoeff() : 0.0;
  };
  for (long k = 0; res.t < t_max; ++k) {
    rk4->step(sys, res.t, x);
    res.t += dt;
    // A mass-blind kinetic measure is enough to see the peak.
    const double ke = x.segment(m.n_pos, m.n_pos).squaredNorm();
    if (ke < ke_prev) {
      x.segment(m.n_pos, m.n_pos).setZero();
      ke_prev = 0;
    } else {
      ke_prev = ke;
    }
    if (k % check_every == 0 && residual() < acc_tol) {
      res.converged = true;
      break;
    }
  }
  x.segment(m.n_pos, m.n_pos).setZero();
  res.max_residual = residual();
  return res;
}

}  // namespace vivfarm::verify
