#include "solver/run/initial_condition.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <vector>

#include "solver/integrate/auto_scheme.hpp"
#include "solver/integrate/damping_split.hpp"
#include "solver/integrate/stepper.hpp"
#include "solver/run/ic_file.hpp"
#include "solver/run/internal/moordyn_relaxation.hpp"

namespace vivfarm::run {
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

// The longest step at which auto's lsrk54 stays stable on the lines' axial modes when they
// are taut, with auto's margin (kAutoStabilityFraction): the elastic ones within its
// imaginary-axis limit (integrate::axial_mode_bound), the axial damping's within its
// real-axis one (Gershgorin: 4 (BA / l) / m_ax per node) unless the plan applies it
// implicitly (lsrk54-damp). A slack start hides both from the Jacobian the plan is made on
// (a slack pendulum's plan took 0.042 s and diverged).
double taut_stable_step(const model::Model& m, const integrate::AutoPlan& plan) {
  double damping = 0;  // 1/s
  for (const auto& line : m.lines) {
    if (plan.damp) break;
    const double l = line.seg_length, m_ax = (line.w + m.env.rho_w * line.area * line.CaAx) * l;
    if (m_ax > 0 && l > 0) damping = std::max(damping, 4 * std::abs(line.BA) / l / m_ax);
  }
  double dt = std::numeric_limits<double>::infinity();
  if (const double elastic = integrate::axial_mode_bound(m); elastic > 0)
    dt = integrate::kAutoStabilityFraction * integrate::kLsrk54ImagStabilityLimit / elastic;
  if (damping > 0)
    dt = std::min(dt, integrate::kAutoStabilityFraction * integrate::kLsrk54RealStabilityLimit / damping);
  return dt;
}

bool too_long(const deck::Options& opt, double dt, RelaxationReport& rep) {
  return relaxation_too_long(opt, dt, rep);
}

// ICgenDynamic 1 (MoorDyn's legacy): the motion itself, drag scaled by CdScaleIC,
// until every line-end force has settled to threshIC over three checks dtIC apart.
void relax_dynamic(physics::System& sys, const deck::Options& opt, double dt, double rms_memory,
                   physics::StateVec& x, RelaxationReport& rep) {
  if (too_long(opt, dt, rep)) return;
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
    if (!x.allFinite()) {
      rep.diverged = true;
      break;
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
// in the current at t = 0, by kinetic damping (Barnes 1977): the motion, with drag
// as in the run, every velocity set to zero whenever the kinetic energy (its
// unweighted proxy v.v) has passed a peak. Each reset removes all kinetic energy,
// so undamped structures settle too. The pseudo-time is stepped by RK4 at the
// deck's dtM, as MoorDyn relaxes; when the deck gives no dtM (its step would be the
// CFL step, which can be unstable or needlessly short) by the auto scheme at its
// own stable step. The path does not matter, only where it ends.
// Checked every block of steps at the block's mean positions (a stiff mode's ringing
// averages out), at rest: converged when the RMS acceleration there has fallen to
// threshIC times the RMS acceleration of the starting state, or of g if that is
// less (all m/s^2, and rad/s^2 for rods), or below 1e-9 m/s^2. The RMS, not the
// largest: near a free end the bending curvature, sqrt(1 - q1.q2) as MoorDyn
// computes it, is rounded at small angles, which alone leaves ~1e-3 m/s^2 at the
// last nodes of a 40-segment cantilever.
void relax_static(physics::System& sys, const deck::Options& opt, const RelaxationStep& step,
                  double rms_memory, physics::StateVec& x, RelaxationReport& rep) {
  const int n_pos = sys.model().n_pos;
  const auto rms_at_rest = [&](const physics::StateVec& state) {
    physics::StateVec rest = state, dx;
    rest.segment(n_pos, n_pos).setZero();
    sys.derivative(0.0, rest, dx, {false, 1.0, 0.0, false});
    return std::sqrt(dx.segment(n_pos, n_pos).squaredNorm() / n_pos);
  };
  if (n_pos == 0) {  // nothing moves: the deck's geometry is the state
    rep.converged = true;
    return;
  }
  std::unique_ptr<integrate::Stepper> stepper;
  double dt = step.dt;
  if (step.rule != StepRule::AutoStable) {
    stepper = relaxation_stepper(dt, rms_memory, 1.0);
  } else {
    integrate::AutoPlan plan = integrate::plan_auto_scheme(sys, x, std::nullopt, rms_memory);
    // The plan sees the start's Jacobian, in which a slack line has no axial stiffness: the
    // relaxation must also be stable once the lines are taut.
    plan.dt = std::min(plan.dt, taut_stable_step(sys.model(), plan));
    dt = plan.dt;
    integrate::StepSettings ss;
    ss.dt = dt;
    ss.rms_memory = rms_memory;
    ss.viv_on = false;
    stepper = integrate::make_auto_stepper(ss, plan);
  }
  if (too_long(opt, dt, rep)) return;
  constexpr int steps_per_check = 200;
  rep.initial_residual = rms_at_rest(x);
  // Relative to the start's residual, but to no more than g (one stiff light scalar far from
  // rest must not loosen the test for the rest), and to no less than kAtRest (a start already
  // at rest, whose residual is round-off, converges).
  constexpr double kAtRest = 1e-9;  // m/s^2
  const double scale = opt.g > 0 ? std::min(rep.initial_residual, opt.g) : rep.initial_residual;
  const double bound = std::max(opt.threshIC * scale, kAtRest);
  if (rep.initial_residual <= bound) {
    rep.residual = rep.initial_residual;
    rep.converged = true;
    return;
  }
  rep.residual = rep.initial_residual;
  physics::StateVec mean, sum = physics::StateVec::Zero(x.size());
  int in_sum = 0;
  double kinetic_before = 0;
  double t = 0;
  for (long steps = 1; t < opt.TmaxIC - 0.5 * dt; ++steps) {
    stepper->step(sys, 0.0, x);  // the current frozen at t = 0
    t += dt;
    if (!x.allFinite()) {
      rep.diverged = true;
      break;
    }
    const double kinetic = x.segment(n_pos, n_pos).squaredNorm();
    if (kinetic < kinetic_before) {
      x.segment(n_pos, n_pos).setZero();
      kinetic_before = 0;
    } else {
      kinetic_before = kinetic;
    }
    sum += x;
    ++in_sum;
    if (steps % steps_per_check != 0) continue;
    mean = sum / static_cast<double>(in_sum);
    for (const auto& rod : sys.model().rods)  // a mean of unit axes, made unit again
      if (rod.state_offset >= 0) mean.segment<3>(rod.state_offset + 3).normalize();
    rep.residual = rms_at_rest(mean);
    if (rep.residual <= bound) {
      rep.converged = true;
      x = mean;
      break;
    }
    sum.setZero();
    in_sum = 0;
  }
  rep.t_used = t;
}

}  // namespace

RelaxationReport make_initial_state(physics::System& sys, const deck::Options& opt,
                                    const RelaxationStep& step, double rms_memory, physics::StateVec& x,
                                    const StartOptions& start) {
  RelaxationReport rep;
  x = sys.initial_state();
  if (start.deck != nullptr && !opt.fileIC.empty()) {
    // Relative to the deck's folder, as MoorDyn reads it.
    if (start.deck->path.empty()) {
      rep.file_error = "fileIC " + opt.fileIC +
                       ": a deck that was not read from a file (a study's stored deck) has no folder to find "
                       "it in";
      return rep;
    }
    const std::filesystem::path file = start.deck->path.parent_path() / opt.fileIC;
    if (Status loaded = load_ic_file(file, *start.deck, sys.model(), x); !loaded) {
      rep.file_error = loaded.error().message;
      return rep;
    }
  }
  if (!(opt.TmaxIC > 0)) return rep;
  rep.relaxed = true;
  rep.stationary = opt.ICgenDynamic == 0;
  const auto& m = sys.model();
  const auto phases = x.segment(2 * m.n_pos, m.n_phase).eval();
  if (start.moordyn) {
    if (rep.stationary)
      relax_static_moordyn(sys, opt, step.dt, x, rep);
    else
      relax_dynamic_moordyn(sys, opt, step.dt, rms_memory, start.scheme, x, rep);
    // The run starts from the relaxed state as MoorDyn hands it over: velocities kept, lift
    // phases untouched, the VIV model's previous accelerations the last evaluation's.
    x.segment(2 * m.n_pos, m.n_phase) = phases;
    x.tail(x.size() - m.memory_offset()).setZero();
    sys.reset_viv_memory();
    sys.keep_last_accelerations_for_viv();
    return rep;
  }
  if (rep.stationary)
    relax_static(sys, opt, step, rms_memory, x, rep);
  else
    relax_dynamic(sys, opt, step.dt, rms_memory, x, rep);
  // Start the run at rest in the relaxed shape, lift phases as at t = 0.
  x.segment(m.n_pos, m.n_pos).setZero();
  x.segment(2 * m.n_pos, m.n_phase) = phases;
  x.tail(x.size() - m.memory_offset()).setZero();
  sys.reset_viv_memory();
  return rep;
}

}  // namespace vivfarm::run
