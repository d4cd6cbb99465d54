// A run's time step, chosen in one place. The run steps at the first of these that applies:
//   1. the step the settings give (RunSettings::dt: --dt, a study's [simulation] dt), under any
//      scheme (auto then plans only which of its forms to run);
//   2. under auto, the auto scheme's stable step, found from the model at its start
//      (integrate/auto_scheme.hpp);
//   3. the deck's dtM;
//   4. without one, MoorDyn's CFL step (deck/deck_time_step.hpp), with a warning.
// That step is then shortened, if need be, so that t_end is a whole number of steps. The
// initial relaxation (TmaxIC > 0) steps at the deck's dtM whatever the run's scheme and step;
// without one, the dynamic relaxation at the CFL step, the static solver at auto's stable step
// (capped by the lines' taut axial modes: a slack start hides them), or, under
// RunSettings::moordyn_compat, at the CFL step as MoorDyn's stationary solver.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/integrate/scheme.hpp"
#include "solver/integrate/stepper.hpp"
#include "solver/physics/system.hpp"
#include "solver/run/simulate.hpp"

namespace vivfarm::run {

// More steps than this, of a run or of its relaxation, is a t_end, TmaxIC or step that
// cannot be meant (at a microsecond a step it is eleven days of wall time); it also keeps a
// step count exact in a double.
inline constexpr double kMaxSteps = 1e12;

// The rule that set a step.
enum class StepRule {
  GivenDt,     // RunSettings::dt
  AutoStable,  // the auto scheme's stable step at the start
  DeckDtM,     // the deck's dtM
  CflStep,     // MoorDyn's CFL step: the deck gives no dtM
};

// The initial relaxation's step: the deck's dtM (DeckDtM), the CFL step (CflStep), or, for the
// static solver, auto's stable step at the relaxation's start (AutoStable, found there).
struct RelaxationStep {
  StepRule rule = StepRule::DeckDtM;
  double dt = 0;  // s, under DeckDtM and CflStep
};

// What a deck and the settings choose, before a model is built.
struct StepChoice {
  integrate::Scheme scheme = integrate::Scheme::Rk2;  // the settings', or the deck's tScheme
  StepRule rule = StepRule::DeckDtM;
  double dt = 0;  // s, the step of `rule`; under AutoStable found from the model (plan_steps)
  RelaxationStep relaxation;
  std::vector<std::string> notes;  // what to warn of: a CFL step; a deck's heun, not MoorDyn's
};

// The scheme (the settings', or the deck's tScheme when they name none) and the rules. Errors:
// a scheme the solver does not step (named at the deck's tScheme row when it is the deck's);
// a deck without dtM whose CFL step is 0 (the reader refuses such a deck first).
Expected<StepChoice> choose_step(const deck::Deck& deck, const RunSettings& settings);

// Whether a run of these settings steps at the deck's dtM, or without one at its CFL step:
// no RunSettings::dt and a scheme other than auto. Otherwise dtM and CFL set at most the
// relaxation's step.
bool steps_at_deck_step(const deck::Deck& deck, const RunSettings& settings);

// The steps of a run: its stepper at a step that ends exactly at t_end, and how many.
struct StepPlan {
  std::unique_ptr<integrate::Stepper> stepper;
  double dt = 0;  // s, the step taken: t_end / steps
  std::int64_t steps = 0;
  std::string auto_plan;  // what auto chose (integrate::describe_auto_plan); empty for another scheme
};

// The plan of `choice` for a run that starts from x0 (after the relaxation), where auto
// finds its step. More than kMaxSteps steps are refused, naming where the step came from.
Expected<StepPlan> plan_steps(const StepChoice& choice, physics::System& sys, const physics::StateVec& x0,
                              const deck::Deck& deck, const RunSettings& settings);

}  // namespace vivfarm::run
