#include "integrate/auto_scheme.hpp"

#include <cmath>
#include <cstdio>

namespace vivfarm::integrate {

double estimate_spectral_radius(physics::System& sys, double t, const physics::StateVec& x,
                                const physics::EvalOptions& opt, int iterations) {
  const auto n = x.size();
  physics::StateVec f0, f1, v(n);
  // A fixed, deterministic start vector with components in every direction.
  for (Eigen::Index i = 0; i < n; ++i) v[i] = 1.0 + 0.5 * std::sin(1.7 * static_cast<double>(i) + 0.3);
  v.normalize();
  sys.derivative(t, x, f0, opt);
  const double xscale = std::max(1.0, x.cwiseAbs().maxCoeff());
  // Geometric mean of |J v_k| over the later iterations: robust to complex
  // pairs (the iterate rotates) and to the slow transients of near-defective
  // (critically damped) axial modes, which a single ratio overestimates.
  double log_sum = 0;
  int counted = 0;
  for (int it = 0; it < iterations; ++it) {
    const double eps = 1e-7 * xscale;
    sys.derivative(t, x + eps * v, f1, opt);
    physics::StateVec jv = (f1 - f0) / eps;
    const double norm = jv.norm();
    if (!(norm > 0)) break;
    v = jv / norm;
    if (it >= iterations / 2) {
      log_sum += std::log(norm);
      ++counted;
    }
  }
  const double rho = counted > 0 ? std::exp(log_sum / counted) : 0.0;
  return rho;
}

AutoPlan plan_auto_scheme(physics::System& sys, const physics::StateVec& x0, std::optional<double> dt,
                          double rms_memory) {
  AutoPlan p;
  physics::EvalOptions opt;
  opt.rms_memory = rms_memory;
  p.spectral_radius = estimate_spectral_radius(sys, 0.0, x0, opt);
  if (dt) {
    p.dt = *dt;
  } else if (p.spectral_radius > 0) {
    p.dt = kAutoStabilityFraction * kRk4RealStabilityLimit / p.spectral_radius;
  } else {
    p.dt = 1e-3;
  }
  char buf[160];
  std::snprintf(buf, sizeof buf, "rk4 with continuous VIV memory, dt %.3g s (rho(J) = %.4g 1/s)", p.dt,
                p.spectral_radius);
  p.description = buf;
  return p;
}

namespace {
class AutoRk4 final : public Stepper {
 public:
  AutoRk4(StepSettings s, std::unique_ptr<Stepper> inner) : Stepper(s), inner_(std::move(inner)) {}
  std::string name() const override { return "auto"; }
  void step(physics::System& sys, double t, physics::StateVec& x) override {
    inner_->step(sys, t, x);
    start_power_ = inner_->start_power();
  }

 private:
  std::unique_ptr<Stepper> inner_;
};
}  // namespace

std::unique_ptr<Stepper> make_auto_stepper(StepSettings s, const AutoPlan& plan) {
  s.dt = plan.dt;
  return std::make_unique<AutoRk4>(s, make_rk4(s));
}

}  // namespace vivfarm::integrate
