// Carpenter and Kennedy's five-stage, fourth-order, two-register Runge-Kutta
// scheme (NASA TM-109112, 1994, solution 3). Its stability interval on the
// negative real axis is |h lambda| <= 4.6567 (RK4: 2.7852), for 5 evaluations
// per step instead of 4: 0.93 per evaluation against RK4's 0.70. The cable's
// step is set by real eigenvalues (the axial damping of its shortest modes),
// so it needs a quarter fewer evaluations than RK4 for the same stability
// (docs/solver-model.md: how auto was chosen).
#include "solver/integrate/low_storage_rk.hpp"

#include <complex>

namespace vivfarm::integrate {

using physics::StateVec;

namespace {

// dy <- a_i dy + h f(t + c_i h, y);  y <- y + b_i dy.
constexpr double kA[5] = {0.0, -567301805773.0 / 1357537059087.0, -2404267990393.0 / 2016746695238.0,
                          -3550918686646.0 / 2091501179385.0, -1275806237668.0 / 842570457699.0};
constexpr double kB[5] = {1432997174477.0 / 9575080441755.0, 5161836677717.0 / 13612068292357.0,
                          1720146321549.0 / 2090206949498.0, 3134564353537.0 / 4481467310338.0,
                          2277821191437.0 / 14882151754819.0};
constexpr double kC[5] = {0.0, 1432997174477.0 / 9575080441755.0, 2526269341429.0 / 6820363962896.0,
                          2006345519317.0 / 3224310063776.0, 2802321613138.0 / 2924317926251.0};

class Lsrk54 final : public Stepper {
 public:
  explicit Lsrk54(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "lsrk54"; }
  void step(physics::System& sys, double t, StateVec& x) override {
    start_power_ = lsrk54_stages(sys, t, settings_.dt, x, eval_options(true), eval_options(false), f_, dy_);
    normalize_rod_axes(sys.model(), x);
  }

 private:
  StateVec f_, dy_;
};

}  // namespace

physics::CablePower lsrk54_stages(physics::System& sys, double t, double h, StateVec& x,
                                  const physics::EvalOptions& first, const physics::EvalOptions& later,
                                  StateVec& f, StateVec& dy) {
  physics::CablePower start;
  for (int i = 0; i < 5; ++i) {
    sys.derivative(t + kC[i] * h, x, f, i == 0 ? first : later);
    if (i == 0) {
      start = sys.cable_power();
      dy = h * f;
    } else {
      dy = kA[i] * dy + h * f;
    }
    x += kB[i] * dy;
  }
  return start;
}

std::unique_ptr<Stepper> make_lsrk54(StepSettings s) { return std::make_unique<Lsrk54>(s); }

double lsrk54_stability_radius(double angle) {
  const std::complex<double> ray = std::polar(1.0, angle);
  const auto amplification = [&](double r) {  // |R(r e^{i angle})|: the scheme applied to y' = lambda y
    const std::complex<double> z = r * ray;
    std::complex<double> y = 1.0, dy = 0.0;
    for (int i = 0; i < 5; ++i) {
      dy = kA[i] * dy + z * y;
      y += kB[i] * dy;
    }
    return std::abs(y);
  };
  constexpr double kStep = 1e-4;
  double r = 0;
  while (r < 10 && amplification(r + kStep) <= 1.0 + 1e-12) r += kStep;
  return r;
}

}  // namespace vivfarm::integrate
