#include <algorithm>

#include "solver/integrate/damping_split.hpp"
#include "solver/integrate/stepper.hpp"

namespace vivfarm::integrate {

using physics::StateVec;

physics::EvalOptions Stepper::eval_options(bool first_of_step) const {
  physics::EvalOptions o;
  o.viv_on = settings_.viv_on;
  o.drag_scale = settings_.drag_scale;
  o.rms_weight = std::min(1.0, settings_.dt / settings_.rms_memory);
  o.advance_memory = first_of_step;
  o.rms_memory = settings_.rms_memory;
  return o;
}

void Stepper::step_by(physics::System& sys, double t, StateVec& x, double h) {
  h_ = h;
  step(sys, t, x);
  h_ = 0;
}

void Stepper::normalize_rod_axes(const model::Model& m, StateVec& x) {
  for (const auto& rod : m.rods)
    if (rod.state_offset >= 0) x.segment<3>(rod.state_offset + 3).normalize();
}

namespace {

class Rk4 final : public Stepper {
 public:
  explicit Rk4(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "rk4"; }
  bool steps_by() const override { return true; }
  void step(physics::System& sys, double t, StateVec& x) override {
    const double h = step_length();
    const auto store = eval_options(true), later = eval_options(false);
    // Which evaluations store the VIV mean squares: by default the stage that reaches t + h
    // (and the very first evaluation); on MoorDyn's clock (StepSettings::moordyn_viv_clock)
    // each stage whose accumulated time is a dtM (the settings' dt) past the last store.
    bool at[4] = {t == 0.0, false, false, true};
    if (settings_.moordyn_viv_clock) {
      if (t == 0.0) clock_ = t_old_ = 0.0;
      const double stage[4] = {clock_, clock_ + 0.5 * h, clock_ + 0.5 * h, clock_ + 0.5 * h + 0.5 * h};
      for (int k = 0; k < 4; ++k) {
        at[k] = stage[k] >= t_old_ + settings_.dt || stage[k] == 0.0;
        if (at[k]) t_old_ = stage[k];
      }
      clock_ = stage[3];
    }
    sys.derivative(t, x, k1_, at[0] ? store : later);
    start_power_ = sys.cable_power();
    tmp_ = x + 0.5 * h * k1_;
    sys.derivative(t + 0.5 * h, tmp_, k2_, at[1] ? store : later);
    tmp_ = x + 0.5 * h * k2_;
    sys.derivative(t + 0.5 * h, tmp_, k3_, at[2] ? store : later);
    tmp_ = x + h * k3_;
    sys.derivative(t + h, tmp_, k4_, at[3] ? store : later);
    x += (h / 6.0) * (k1_ + 2.0 * k2_ + 2.0 * k3_ + k4_);
    normalize_rod_axes(sys.model(), x);
  }

 private:
  StateVec k1_, k2_, k3_, k4_, tmp_;
  double clock_ = 0, t_old_ = 0;  // s, MoorDyn's accumulated stage time and its last store's
};

// MoorDyn's RK2 (its default scheme): the midpoint method. MoorDyn stores the
// VIV mean squares at the first stage, which reaches the step's start time.
class Rk2 final : public Stepper {
 public:
  explicit Rk2(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "rk2"; }
  bool steps_by() const override { return true; }
  void step(physics::System& sys, double t, StateVec& x) override {
    const double h = step_length();
    sys.derivative(t, x, k1_, eval_options(true));
    start_power_ = sys.cable_power();
    tmp_ = x + 0.5 * h * k1_;
    sys.derivative(t + 0.5 * h, tmp_, k2_, eval_options(false));
    x += h * k2_;
    normalize_rod_axes(sys.model(), x);
  }

 private:
  StateVec k1_, k2_, tmp_;
};

// Heun's two-stage method (explicit trapezoid). Not MoorDyn's "heun", which makes
// one evaluation per step from the previous step's derivative.
class Heun final : public Stepper {
 public:
  explicit Heun(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "heun"; }
  bool steps_by() const override { return true; }
  void step(physics::System& sys, double t, StateVec& x) override {
    const double h = step_length();
    sys.derivative(t, x, k1_, eval_options(true));
    start_power_ = sys.cable_power();
    tmp_ = x + h * k1_;
    sys.derivative(t + h, tmp_, k2_, eval_options(false));
    x += (0.5 * h) * (k1_ + k2_);
    normalize_rod_axes(sys.model(), x);
  }

 private:
  StateVec k1_, k2_, tmp_;
};

class Euler final : public Stepper {
 public:
  explicit Euler(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "euler"; }
  bool steps_by() const override { return true; }
  void step(physics::System& sys, double t, StateVec& x) override {
    sys.derivative(t, x, k1_, eval_options(true));
    start_power_ = sys.cable_power();
    x += step_length() * k1_;
    normalize_rod_axes(sys.model(), x);
  }

 private:
  StateVec k1_;
};

}  // namespace

std::unique_ptr<Stepper> make_rk4(StepSettings s) { return std::make_unique<Rk4>(s); }
std::unique_ptr<Stepper> make_rk2(StepSettings s) { return std::make_unique<Rk2>(s); }
std::unique_ptr<Stepper> make_heun(StepSettings s) { return std::make_unique<Heun>(s); }
std::unique_ptr<Stepper> make_euler(StepSettings s) { return std::make_unique<Euler>(s); }

Expected<std::unique_ptr<Stepper>> make_stepper(Scheme scheme, StepSettings s) {
  switch (scheme) {
    case Scheme::Rk4:
    case Scheme::Rk4c:
      return make_rk4(s);
    case Scheme::Rk2:
      return make_rk2(s);
    case Scheme::Heun:
      return make_heun(s);
    case Scheme::Euler:
      return make_euler(s);
    case Scheme::Lsrk54:
      return make_lsrk54(s);
    case Scheme::Lsrk54Split:
      return make_lsrk54_split(s);
    case Scheme::Lsrk54Damp:
      return make_lsrk54_damp(s);
    case Scheme::Auto:
      break;
  }
  return Error{"the auto scheme is planned per run (integrate::make_auto_stepper), not made by name"};
}

}  // namespace vivfarm::integrate
