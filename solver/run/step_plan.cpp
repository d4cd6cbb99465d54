#include "solver/run/step_plan.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "base/text.hpp"
#include "solver/deck/deck_time_step.hpp"
#include "solver/integrate/auto_scheme.hpp"
#include "solver/run/internal/seconds.hpp"

namespace vivfarm::run {
namespace {

bool gives_dtM(const deck::Options& o) { return o.given.count("dtM") > 0; }

// The run's rule, for a scheme already known: as the header lists them.
StepRule run_rule(integrate::Scheme scheme, const RunSettings& settings, const deck::Options& o) {
  if (settings.dt) return StepRule::GivenDt;
  if (scheme == integrate::Scheme::Auto) return StepRule::AutoStable;
  return gives_dtM(o) ? StepRule::DeckDtM : StepRule::CflStep;
}

Expected<integrate::Scheme> scheme_of(const deck::Deck& deck, const RunSettings& settings) {
  const std::string& name = settings.scheme.empty() ? deck.options.tScheme : settings.scheme;
  if (const auto scheme = integrate::parse_scheme(name)) return *scheme;
  if (!settings.scheme.empty())
    return Error{"unknown time scheme '" + name + "' (supported: " + integrate::kKnownSchemes + ")"};
  return Error{deck.option_row("tScheme") + ": expected tScheme to be one that vivfarm steps (" +
               integrate::kKnownSchemes + "; MoorDyn's others are not supported), got '" + name +
               "'; or choose one with --scheme"};
}

std::string cfl_note(const deck::Options& o, const deck::CflStep& step) {
  return text::located(o.section_at.file, o.section_at.line,
                       "dtM is not given: the time step is MoorDyn's CFL step, CFL " +
                           text::format_real(o.CFL) + " x 2 pi (L/N) sqrt(w/EA) of line " +
                           std::to_string(step.line->id) + " = " + text::format_real(step.dt) +
                           " s (it can be unstable for a cable; --scheme auto picks a stable step)");
}

}  // namespace

Expected<StepChoice> choose_step(const deck::Deck& deck, const RunSettings& settings) {
  const deck::Options& o = deck.options;
  StepChoice choice;
  auto scheme = scheme_of(deck, settings);
  if (!scheme) return scheme.error();
  choice.scheme = *scheme;
  choice.rule = run_rule(choice.scheme, settings, o);
  // MoorDyn relaxes at its CFL step when the deck gives no dtM, as its dynamic relaxation
  // does here; vivfarm's static solver at auto's stable step.
  const bool cfl_relaxation = o.ICgenDynamic != 0 || settings.moordyn_compat;
  std::optional<deck::CflStep> cfl;
  if (!gives_dtM(o) && (choice.rule == StepRule::CflStep || cfl_relaxation)) {
    auto step = deck::cfl_time_step(deck);
    if (!step)
      return text::expected_error(o.section_at.file, o.section_at.line, step.error().message, "none");
    cfl = *step;
  }
  switch (choice.rule) {
    case StepRule::GivenDt:
      choice.dt = *settings.dt;
      break;
    case StepRule::AutoStable:
      break;
    case StepRule::DeckDtM:
      choice.dt = o.dtM;
      break;
    case StepRule::CflStep:
      choice.dt = cfl->dt;
      choice.notes.push_back(cfl_note(o, *cfl));
      break;
  }
  if (gives_dtM(o))
    choice.relaxation = {StepRule::DeckDtM, o.dtM};
  else if (cfl_relaxation)
    choice.relaxation = {StepRule::CflStep, cfl->dt};
  else
    choice.relaxation = {StepRule::AutoStable, 0.0};
  // MoorDyn's "heun" is a one-evaluation scheme; the deck's heun runs a two-stage one.
  if (settings.scheme.empty() && choice.scheme == integrate::Scheme::Heun)
    choice.notes.push_back(
        deck.option_row("tScheme") +
        ": tScheme heun runs Heun's two-stage method here, not MoorDyn's one-evaluation heun");
  return choice;
}

bool steps_at_deck_step(const deck::Deck& deck, const RunSettings& settings) {
  const auto scheme = scheme_of(deck, settings);
  const StepRule rule = run_rule(scheme ? *scheme : integrate::Scheme::Rk2, settings, deck.options);
  return rule == StepRule::DeckDtM || rule == StepRule::CflStep;
}

Expected<StepPlan> plan_steps(const StepChoice& choice, physics::System& sys, const physics::StateVec& x0,
                              const deck::Deck& deck, const RunSettings& settings) {
  std::optional<integrate::AutoPlan> plan;
  double dt = choice.dt;
  if (choice.scheme == integrate::Scheme::Auto) {
    plan = integrate::plan_auto_scheme(sys, x0, settings.dt, settings.viv_rms_memory);
    dt = plan->dt;
  } else if (!(dt > 0)) {
    return Error{"the time step must be positive (dtM in OPTIONS or --dt)"};
  }
  // Whole steps that end exactly at t_end, so E(t_end) and the window end are exact.
  const double whole = std::max(1.0, std::ceil(settings.t_end / dt - 1e-9));
  if (!(whole <= kMaxSteps)) {
    // Named where the step comes from: --dt, auto's stable step, or the deck's dtM row.
    const std::string count =
        " is " + seconds(whole) + " steps, more than " + seconds(kMaxSteps) + "; shorten t_end";
    const std::string span = "t_end " + seconds(settings.t_end) + " s at ";
    switch (choice.rule) {
      case StepRule::GivenDt:
        return Error{span + "--dt " + seconds(dt) + " s" + count + " or lengthen --dt"};
      case StepRule::AutoStable:
        return Error{span + "the auto scheme's stable step of " + seconds(dt) +
                     " s (set by the model's fastest mode: check the deck's stiffnesses and masses and the "
                     "current's speeds)" +
                     count};
      case StepRule::DeckDtM:
      case StepRule::CflStep:
        return Error{deck.option_row("dtM") + ": " + span + "dtM " + seconds(dt) + " s" + count +
                     " or lengthen dtM"};
    }
  }
  StepPlan out;
  out.steps = static_cast<std::int64_t>(whole);
  out.dt = settings.t_end / whole;
  integrate::StepSettings ss;
  ss.dt = out.dt;
  ss.rms_memory = settings.viv_rms_memory;
  ss.moordyn_viv_clock = settings.moordyn_compat;
  if (plan) {
    plan->dt = out.dt;
    out.auto_plan = integrate::describe_auto_plan(*plan);
    out.stepper = integrate::make_auto_stepper(ss, *plan);
  } else {
    auto made = integrate::make_stepper(choice.scheme, ss);
    if (!made) return made.error();
    out.stepper = std::move(*made);
  }
  return out;
}

}  // namespace vivfarm::run
