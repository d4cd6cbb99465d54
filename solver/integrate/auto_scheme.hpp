// `--scheme auto`: the project's recommended scheme and step for 1 % accuracy.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include "integrate/stepper.hpp"
#include "model/model.hpp"

namespace vivfarm::integrate {

struct AutoPlan {
  double dt = 0;              // s, the cable's step
  std::string description;    // what was chosen and why, for logs and --json
};

// Chooses the step from the model (an explicit dt overrides the choice).
AutoPlan plan_auto_scheme(const model::Model& m, std::optional<double> dt);
std::unique_ptr<Stepper> make_auto_stepper(const model::Model& m, StepSettings s, const AutoPlan& plan);

}  // namespace vivfarm::integrate
