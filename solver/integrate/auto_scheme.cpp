#include "integrate/auto_scheme.hpp"

namespace vivfarm::integrate {

AutoPlan plan_auto_scheme(const model::Model&, std::optional<double> dt) {
  AutoPlan p;
  p.dt = dt.value_or(1e-4);
  p.description = "rk4";
  return p;
}

std::unique_ptr<Stepper> make_auto_stepper(const model::Model&, StepSettings s, const AutoPlan& plan) {
  s.dt = plan.dt;
  return make_rk4(s);
}

}  // namespace vivfarm::integrate
