#include "solver/run/internal/moordyn_relaxation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <vector>

#include "solver/integrate/stepper.hpp"

namespace vivfarm::run {
namespace {

constexpr unsigned kChecks = 9;  // MoorDyn's convergence_iters

// The run's scheme at step h, VIV off, drag scaled.
std::unique_ptr<integrate::Stepper> stepper_at(integrate::Scheme scheme, double h, double rms_memory,
                                               double drag_scale) {
  integrate::StepSettings s;
  s.dt = h;
  s.rms_memory = rms_memory;
  s.viv_on = false;
  s.drag_scale = drag_scale;
  auto made = integrate::make_stepper(scheme, s);
  return made ? std::move(*made) : integrate::make_rk2(s);
}

// |T + C| of line k's end-B segment at the last evaluation, N (MoorDyn's getNodeTen(N)).
double fairlead_tension(const physics::System& sys, size_t k) {
  const auto& line = sys.model().lines[k];
  const auto& w = sys.lines()[k];
  const auto j = static_cast<size_t>(line.n_segs - 1);
  const double l = line.seg_length, ls = w.lstr[j];
  const double spring = ls > l ? line.EA / l * (ls - l) : 0.0;
  const double damping = line.BA / l * w.qs[j].dot(w.rd[j + 1] - w.rd[j]);
  return std::abs(spring + damping);
}

double unstretched_length(const model::LineModel& line) {
  return line.unstr_length > 0 ? line.unstr_length : line.seg_length * line.n_segs;
}

}  // namespace

void relax_dynamic_moordyn(physics::System& sys, const deck::Options& opt, double dt, double rms_memory,
                           integrate::Scheme scheme, physics::StateVec& x, RelaxationReport& rep) {
  rep.moordyn = true;
  if (relaxation_too_long(opt, dt, rep)) return;
  const size_t n_lines = sys.model().lines.size();
  const double block = opt.dtIC / (kChecks + 1) / (kChecks + 1);
  auto full = stepper_at(scheme, dt, rms_memory, opt.CdScaleIC);
  std::vector<double> fair(n_lines, 0.0);
  std::vector<std::vector<double>> before(n_lines, std::vector<double>(kChecks));
  for (auto& v : before)
    for (unsigned i = 0; i < kChecks; ++i) v[i] = i;  // MoorDyn's start values 0..8
  double t = 0;
  bool converged = false;
  for (unsigned block_no = 1; (opt.TmaxIC - t) > std::numeric_limits<double>::min(); ++block_no) {
    double left = block, h;
    while ((h = left) > 0.0) {
      h = std::min(h, dt);
      if (h == dt)
        full->step(sys, t, x);
      else
        stepper_at(scheme, h, rms_memory, opt.CdScaleIC)->step(sys, t, x);
      t += h;
      left -= h;
    }
    if (!x.allFinite()) {
      rep.diverged = true;
      break;
    }
    for (size_t k = 0; k < n_lines; ++k) {
      for (unsigned i = kChecks - 1; i > 0; --i) before[k][i] = before[k][i - 1];
      before[k][0] = fair[k];
      fair[k] = fairlead_tension(sys, k);
    }
    if (block_no > kChecks) {
      converged = true;
      for (size_t k = 0; k < n_lines && converged; ++k)
        for (unsigned i = 0; i < kChecks && converged; ++i)
          converged = std::abs(fair[k] / before[k][i] - 1.0) <= opt.threshIC;
      if (converged) break;
    }
  }
  rep.converged = converged && !rep.diverged;
  rep.t_used = t;
}

void relax_static_moordyn(physics::System& sys, const deck::Options& opt, double dt, physics::StateVec& x,
                          RelaxationReport& rep) {
  rep.moordyn = true;
  const auto& m = sys.model();
  const int nv = m.n_pos;
  if (relaxation_too_long(opt, dt, rep)) return;
  if (nv == 0) {
    rep.converged = true;
    return;
  }
  double cfl = 0;
  for (const auto& line : m.lines) {
    const double l = unstretched_length(line) / line.n_segs;
    if (line.EA > 0 && line.w > 0)
      cfl = std::max(cfl, dt / (2 * std::numbers::pi * l * std::sqrt(line.w / line.EA)));
  }
  cfl = std::min(cfl, 1.0);
  // The moving parts' offsets: line internal nodes, free points, free rods (centre; the axis
  // apart), sliders (scalars).
  std::vector<int> vec3_at, scalar_at, rod_at;
  for (const auto& line : m.lines)
    for (int i = 1; i < line.n_segs; ++i) vec3_at.push_back(line.state_offset + 3 * (i - 1));
  for (const auto& p : m.points)
    if (p.state_offset >= 0) vec3_at.push_back(p.state_offset);
  for (const auto& r : m.rods)
    if (r.state_offset >= 0) rod_at.push_back(r.state_offset);
  for (const auto& s : m.sliders) scalar_at.push_back(s.state_offset);
  const physics::EvalOptions eo{false, 1.0, 0.0, false};
  physics::StateVec dx, previous = x;
  const auto evaluate = [&]() {
    sys.derivative(0.0, x, dx, eo);  // the current at t = 0: MoorDyn's main clock stands still
    double e = 0;
    for (int o : vec3_at) e += dx.segment<3>(nv + o).norm();
    for (int o : rod_at) e += dx.segment<3>(nv + o).norm();
    for (int o : scalar_at) e += std::abs(dx[nv + o]);
    return e;
  };
  double booster = 1.0, error = 0.0, first = 0.0;
  double block_before = std::numeric_limits<double>::max();
  double t = 0;
  while ((opt.TmaxIC - t) > std::numeric_limits<double>::min()) {
    double left = opt.dtIC, h;
    while ((h = left) > 0.0) {
      h = std::min(h, dt);
      const double error_before = error;
      error = evaluate();
      if (error_before != 0.0) {
        if (error_before >= error) {
          booster *= 1.01;
        } else {
          booster /= 1.01;
          x = 0.5 * x + 0.5 * previous;
          error = evaluate();
        }
      }
      booster = std::clamp(booster, 0.1, 50.0);
      double step = booster * h;
      for (const auto& line : m.lines)
        step = std::min(step, cfl * (unstretched_length(line) / line.n_segs) / (0.5 * h * error));
      previous = x;
      const double move = step * 0.5 * h;  // s^2: positions += move a; velocities never change
      for (int o : vec3_at) x.segment<3>(o) += move * dx.segment<3>(nv + o);
      for (int o : scalar_at) x[o] += move * dx[nv + o];
      for (int o : rod_at) {
        x.segment<3>(o) += move * dx.segment<3>(nv + o);
        const model::Vec3 turn = move * dx.segment<3>(nv + o + 3), e = x.segment<3>(o + 3);
        x.segment<3>(o + 3) = (e + turn.cross(e)).normalized();
      }
      if (t == 0.0) first = rep.initial_residual = error;
      t += h;
      left -= h;
      if (!x.allFinite()) {
        rep.diverged = true;
        rep.t_used = t;
        return;
      }
    }
    rep.residual = error;
    if (error == 0.0 || error / first < opt.threshIC ||
        std::abs(block_before - error) / block_before < opt.threshIC) {
      rep.converged = true;
      break;
    }
    block_before = error;
  }
  rep.t_used = t;
}

}  // namespace vivfarm::run
