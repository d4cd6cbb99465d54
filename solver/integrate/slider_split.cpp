// "lsrk54-split": Strang splitting of the slider chords from everything else.
// Per step of h: the chords' flow over h/2 (sub-stepped to resolve the
// hardening contact, physics/slider_chords.hpp), one lsrk54 step of the rest
// with slider offsets held and chords slack, the chords' flow over h/2 again.
// The rest is the cable's problem and steps at the cable's rate; the chords
// never limit the step, and the impulse they exchange between mass and rod is
// exact within each sub-step. Second order in h in the coupling, fourth in
// the cable alone (docs/solver-model.md: the auto scheme).
#include "integrate/low_storage_rk.hpp"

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
    first.split_slider_chords = later.split_slider_chords = true;
    // The chords' flow uses the generalised mass of the last evaluation.
    if (!primed_) {
      sys.derivative(t, x, f_, later);
      primed_ = true;
    }
    sys.advance_slider_chords(x, 0.5 * h);
    start_power_ = lsrk54_stages(sys, t, h, x, first, later, f_, dy_);
    normalize_rod_axes(sys.model(), x);
    sys.advance_slider_chords(x, 0.5 * h);
  }

 private:
  StateVec f_, dy_;
  bool primed_ = false;
};

}  // namespace

std::unique_ptr<Stepper> make_lsrk54_split(StepSettings s) { return std::make_unique<Lsrk54Split>(s); }

}  // namespace vivfarm::integrate
