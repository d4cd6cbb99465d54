#include "run/initial_condition.hpp"

#include <cmath>
#include <vector>

#include "integrate/stepper.hpp"

namespace vivfarm::solver {
namespace {

std::vector<double> end_tensions(const physics::System& sys) {
  std::vector<double> out;
  for (const auto& w : sys.lines()) {
    out.push_back(w.force.front().norm());
    out.push_back(w.force.back().norm());
  }
  return out;
}

}  // namespace

RelaxationReport make_initial_state(physics::System& sys, const deck::Options& opt, double dt,
                                    double rms_memory, physics::StateVec& x) {
  RelaxationReport rep;
  x = sys.initial_state();
  if (!(opt.TmaxIC > 0)) return rep;
  rep.relaxed = true;
  integrate::StepSettings s;
  s.dt = dt;
  s.rms_memory = rms_memory;
  s.viv_on = false;
  s.drag_scale = opt.CdScaleIC;
  auto stepper = integrate::make_rk4(s);
  const int steps_per_check = std::max(1, static_cast<int>(std::lround(opt.dtIC / dt)));
  const auto phases = x.segment(2 * sys.model().n_pos, sys.model().n_phase).eval();
  std::vector<std::vector<double>> history;
  physics::StateVec dx;
  double t = 0;
  while (t < opt.TmaxIC - 0.5 * dt) {
    for (int k = 0; k < steps_per_check && t < opt.TmaxIC - 0.5 * dt; ++k) {
      stepper->step(sys, 0.0, x);  // the current frozen at t = 0
      t += dt;
    }
    sys.derivative(0.0, x, dx, {false, opt.CdScaleIC, 0.0, false});
    history.push_back(end_tensions(sys));
    if (history.size() >= 3) {
      const auto& a = history[history.size() - 3];
      const auto& b = history[history.size() - 2];
      const auto& c = history.back();
      bool steady = true;
      for (size_t i = 0; i < c.size() && steady; ++i) {
        const double ref = std::max(std::abs(c[i]), 1e-12);
        steady = std::abs(c[i] - b[i]) / ref < opt.threshIC && std::abs(c[i] - a[i]) / ref < opt.threshIC;
      }
      if (steady) {
        rep.converged = true;
        break;
      }
    }
  }
  rep.t_used = t;
  // Start the run at rest in the relaxed shape, lift phases as at t = 0.
  const auto& m = sys.model();
  x.segment(m.n_pos, m.n_pos).setZero();
  x.segment(2 * m.n_pos, m.n_phase) = phases;
  x.tail(x.size() - m.memory_offset()).setZero();
  sys.reset_viv_memory();
  return rep;
}

}  // namespace vivfarm::solver
