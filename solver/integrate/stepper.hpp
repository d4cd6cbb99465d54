// Time steppers over a System. A stepper advances (t, x) by one step and
// reports the cable y-power at the start of that step (the metrics integrate it).
#pragma once

#include <memory>
#include <string>

#include "base/expected.hpp"
#include "solver/integrate/scheme.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::integrate {

struct StepSettings {
  double dt = 1e-4;          // s
  double rms_memory = 0.05;  // s, Thorsen running-RMS memory T_rms
  bool viv_on = true;
  double drag_scale = 1.0;
  // rk4: store the VIV mean squares when MoorDyn v2.7.1 does (Line::getStateDeriv: at an
  // evaluation whose time t >= t_old + dtM, or t == 0, then t_old = t), on the stage clock
  // its RK4 accumulates (t += h/2 twice a step). In floating point that stores mostly at
  // the k2 stage, in some stretches only every 1.5 steps. For comparisons; by default the
  // store is at the stage that reaches t + h, once a step.
  bool moordyn_viv_clock = false;
};

class Stepper {
 public:
  virtual ~Stepper() = default;
  virtual std::string name() const = 0;
  // Advances x from t to t + dt.
  virtual void step(physics::System& sys, double t, physics::StateVec& x) = 0;
  // Advances x from t to t + h, a step of another length, for the remainder steps of a run
  // stepped to each output time as MoorDyn's C API steps it (RunSettings::moordyn_compat):
  // the VIV memory's weight and store interval stay those of the step. Honoured by rk4,
  // rk2, heun and euler (steps_by()); the others take their own step.
  void step_by(physics::System& sys, double t, physics::StateVec& x, double h);
  virtual bool steps_by() const { return false; }
  // Cable y-power at the start of the last step (from its first evaluation), W.
  physics::CablePower start_power() const { return start_power_; }
  const StepSettings& settings() const { return settings_; }

 protected:
  explicit Stepper(StepSettings s) : settings_(s) {}
  // The length of the step being taken: the settings' dt, or step_by's h.
  double step_length() const { return h_ > 0 ? h_ : settings_.dt; }
  physics::EvalOptions eval_options(bool first_of_step) const;
  // Keeps each free rod's axis a unit vector after a step.
  static void normalize_rod_axes(const model::Model& m, physics::StateVec& x);
  StepSettings settings_;
  physics::CablePower start_power_;

 private:
  double h_ = 0;  // s, step_by's length while it runs
};

// "rk4": classic 4-stage Runge-Kutta over the whole state, as MoorDyn steps it.
std::unique_ptr<Stepper> make_rk4(StepSettings s);
// "rk2": the midpoint method, as MoorDyn steps it. "heun": Heun's two-stage
// method (not MoorDyn's one-evaluation heun). "euler": forward Euler.
std::unique_ptr<Stepper> make_rk2(StepSettings s);
std::unique_ptr<Stepper> make_heun(StepSettings s);
std::unique_ptr<Stepper> make_euler(StepSettings s);
// "lsrk54": Carpenter-Kennedy five-stage fourth-order low-storage Runge-Kutta
// (larger real stability interval per evaluation than RK4; used by auto).
std::unique_ptr<Stepper> make_lsrk54(StepSettings s);
// "lsrk54-split": lsrk54 for everything but the BNES chords (of sliders, and of
// masses hung from a free rod, which ride on their rods in lsrk54's step),
// whose own flow is sub-stepped in a Strang splitting around it (slider_split.cpp).
std::unique_ptr<Stepper> make_lsrk54_split(StepSettings s);

// The stepper of a scheme (rk4c and lsrk54 are RK4 and lsrk54 for runs with the VIV mean
// squares as state). Auto has none of its own: it is planned per run (make_auto_stepper).
Expected<std::unique_ptr<Stepper>> make_stepper(Scheme scheme, StepSettings s);

}  // namespace vivfarm::integrate
