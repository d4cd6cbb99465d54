#include "run/initial_condition.hpp"

#include <algorithm>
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

std::unique_ptr<integrate::Stepper> relaxation_stepper(double dt, double rms_memory, double drag_scale) {
  integrate::StepSettings s;
  s.dt = dt;
  s.rms_memory = rms_memory;
  s.viv_on = false;
  s.drag_scale = drag_scale;
  return integrate::make_rk4(s);
}

// ICgenDynamic 1 (MoorDyn's legacy): the motion itself, drag scaled by CdScaleIC,
// until every line-end force has settled to threshIC over three checks dtIC apart.
void relax_dynamic(physics::System& sys, const deck::Options& opt, double dt, double rms_memory,
                   physics::StateVec& x, RelaxationReport& rep) {
  auto stepper = relaxation_stepper(dt, rms_memory, opt.CdScaleIC);
  const int steps_per_check = std::max(1, static_cast<int>(std::lround(opt.dtIC / dt)));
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
}

// ICgenDynamic 0 (MoorDyn's default, a stationary solver): the static equilibrium
// in the current at t = 0, by kinetic damping (Barnes 1977): the motion at the
// run's step with drag as in the run, every velocity set to zero whenever the
// kinetic energy (its unweighted proxy v.v) has passed a peak. Each reset removes
// all kinetic energy, so undamped structures settle too. Checked on the positions
// averaged over each block of steps (a stiff mode's ringing averages out): converged
// when, at rest there, the RMS of the accelerations (m/s^2, and rad/s^2 for rods) is
// below threshIC g. The RMS rather than the largest: near a free end the bending
// curvature, from sqrt(1 - q1.q2) as MoorDyn computes it, is rounded at small angles,
// and that alone leaves ~1e-3 m/s^2 at the last nodes of a 40-segment cantilever.
void relax_static(physics::System& sys, const deck::Options& opt, double dt, double rms_memory,
                  physics::StateVec& x, RelaxationReport& rep) {
  auto stepper = relaxation_stepper(dt, rms_memory, 1.0);
  const int n_pos = sys.model().n_pos;
  constexpr int kStepsPerCheck = 200;
  const double bound = opt.threshIC * opt.g;
  physics::StateVec dx, mean, sum = x;  // positions summed over the block so far
  int in_sum = 1;
  double kinetic_before = 0;
  double t = 0;
  long steps = 0;
  while (true) {
    if (steps % kStepsPerCheck == 0) {
      mean = sum / static_cast<double>(in_sum);
      mean.segment(n_pos, n_pos).setZero();
      for (const auto& rod : sys.model().rods)  // a mean of unit axes, made unit again
        if (rod.state_offset >= 0) mean.segment<3>(rod.state_offset + 3).normalize();
      sys.derivative(0.0, mean, dx, {false, 1.0, 0.0, false});
      rep.residual = std::sqrt(dx.segment(n_pos, n_pos).squaredNorm() / n_pos);
      if (rep.residual < bound) {
        rep.converged = true;
        x = mean;
        break;
      }
      sum.setZero();
      in_sum = 0;
    }
    if (t >= opt.TmaxIC - 0.5 * dt) break;
    stepper->step(sys, 0.0, x);  // the current frozen at t = 0
    t += dt;
    ++steps;
    const double kinetic = x.segment(n_pos, n_pos).squaredNorm();
    if (kinetic < kinetic_before) {
      x.segment(n_pos, n_pos).setZero();
      kinetic_before = 0;
    } else {
      kinetic_before = kinetic;
    }
    sum += x;
    ++in_sum;
  }
  rep.t_used = t;
}

}  // namespace

RelaxationReport make_initial_state(physics::System& sys, const deck::Options& opt, double dt,
                                    double rms_memory, physics::StateVec& x) {
  RelaxationReport rep;
  x = sys.initial_state();
  if (!(opt.TmaxIC > 0)) return rep;
  rep.relaxed = true;
  rep.stationary = opt.ICgenDynamic == 0;
  const auto phases = x.segment(2 * sys.model().n_pos, sys.model().n_phase).eval();
  if (rep.stationary)
    relax_static(sys, opt, dt, rms_memory, x, rep);
  else
    relax_dynamic(sys, opt, dt, rms_memory, x, rep);
  // Start the run at rest in the relaxed shape, lift phases as at t = 0.
  const auto& m = sys.model();
  x.segment(m.n_pos, m.n_pos).setZero();
  x.segment(2 * m.n_pos, m.n_phase) = phases;
  x.tail(x.size() - m.memory_offset()).setZero();
  sys.reset_viv_memory();
  return rep;
}

}  // namespace vivfarm::solver
