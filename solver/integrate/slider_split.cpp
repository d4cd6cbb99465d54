// "lsrk54-split": Strang splitting of the BNES chords from everything else.
// Per step of h: the chords' flow over h/2 (sub-stepped to resolve the
// hardening contact: physics/slider_chords.hpp for sliders,
// physics/carried_points.hpp for masses on chords without a slider), one
// lsrk54 step of the rest with slider offsets held, chord-hung masses carried
// by their rods and the chords slack, the chords' flow over h/2 again.
// The rest is the cable's problem and steps at the cable's rate; the chords
// never limit the step, and the impulse they exchange between mass and rod is
// exact within each sub-step. Second order in h in the coupling, fourth in
// the cable alone (docs/solver-model.md: the auto scheme).
#include "solver/integrate/low_storage_rk.hpp"

namespace vivfarm::integrate {

using physics::StateVec;

namespace {

class Lsrk54Split final : public Stepper {
 public:
  explicit Lsrk54Split(StepSettings s) : Stepper(s) {}
  std::string name() const override { return "lsrk54-split"; }
  void step(physics::System& sys, double t, StateVec& x) override {
    const double h = settings_.dt;
    auto first = eval_options(true), later = eval_options(false);
    first.split_chords = later.split_chords = true;
    // The chords' flow uses the generalised mass of the last evaluation.
    if (!primed_) {
      sys.derivative(t, x, f_, later);
      primed_ = true;
    }
    sys.advance_chord_flows(x, 0.5 * h);
    start_power_ = lsrk54_stages(sys, t, h, x, first, later, f_, dy_);
    normalize_rod_axes(sys.model(), x);
    // Carried points: the chords' flow takes the carrying force q of the state
    // the cable flow ends on, one evaluation more per step. With the last
    // stage's q instead (from t + 0.96 h, at that stage's state), the sensors
    // of the EA 1e10 deck without sliders end 2 s 2.3-3.7 % of their peak off
    // fine RK4 instead of 0.7-1.2 % (docs/solver-model.md).
    if (sys.has_carried_points()) sys.derivative(t + h, x, f_, later);
    sys.advance_chord_flows(x, 0.5 * h);
  }

 private:
  StateVec f_, dy_;
  bool primed_ = false;
};

}  // namespace

std::unique_ptr<Stepper> make_lsrk54_split(StepSettings s) { return std::make_unique<Lsrk54Split>(s); }

}  // namespace vivfarm::integrate
