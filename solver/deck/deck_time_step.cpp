// The time step of a deck without dtM, as MoorDyn v2 sets it (MoorDyn2.cpp,
// Init): CFL times the shortest line-segment period 2 pi (L/N) sqrt(w/EA), w the
// line type's mass per length without added mass. Points, rods and bodies set
// no shorter step there. With dtM given, MoorDyn ignores CFL.
#include <cmath>
#include <numbers>

#include "base/text.hpp"
#include "solver/deck/internal/deck_parse.hpp"

namespace vivfarm::deck {

Expected<CflStep> cfl_time_step(const Deck& deck) {
  CflStep step;
  double period = 0;
  for (const Line& line : deck.lines) {
    const LineType* type = deck.find_line_type(line.type);
    if (type == nullptr || line.num_segs < 1) continue;  // refused elsewhere
    const double seg = line.unstretched_length / line.num_segs;
    const double p = 2.0 * std::numbers::pi * seg * std::sqrt(type->mass_per_length / type->EA);
    if (step.line == nullptr || p < period) {
      step.line = &line;
      period = p;
    }
  }
  if (step.line == nullptr || !(period > 0))
    return Error{"option dtM (time step) in OPTIONS: without it the step is MoorDyn's CFL step, and line " +
                 std::to_string(step.line ? step.line->id : 0) + " (type " +
                 (step.line ? step.line->type : std::string("?")) + ", Mass/m 0) makes that step 0"};
  step.dt = deck.options.CFL * period;
  return step;
}

namespace {

std::string derived_step_note(const Options& o, const CflStep& step) {
  return text::located(o.derived_dtM_at.file, o.derived_dtM_at.line,
                       "dtM is not given: the time step is MoorDyn's CFL step, CFL " +
                           text::format_real(o.CFL) + " x 2 pi (L/N) sqrt(w/EA) of line " +
                           std::to_string(step.line->id) + " = " + text::format_real(step.dt) +
                           " s (it can be unstable for a cable; --scheme auto picks a stable step)");
}

}  // namespace

Status apply_cfl_time_step(Deck& deck) {
  Expected<CflStep> step = cfl_time_step(deck);
  if (!step) return step.error();
  Options& o = deck.options;
  o.dtM = step->dt;
  if (o.derived_dtM_note && *o.derived_dtM_note < deck.warnings.size())
    deck.warnings[*o.derived_dtM_note] = derived_step_note(o, *step);
  return ok_status();
}

Status derive_time_step(Deck& deck, const std::string& file, int options_line) {
  Options& o = deck.options;
  if (o.given.count("dtM") > 0) {
    if (const auto cfl = o.given_at.find("CFL"); cfl != o.given_at.end())
      deck.warnings.push_back(text::located(cfl->second.file, cfl->second.line,
                                            "option CFL is ignored: dtM sets the time step, as in MoorDyn"));
    return ok_status();
  }
  Expected<CflStep> step = cfl_time_step(deck);
  if (!step) return text::expected_error(file, options_line, step.error().message, "none");
  o.dtM = step->dt;
  o.derived_dtM_at = SourceLoc{file, options_line};
  o.derived_dtM_note = deck.warnings.size();
  deck.warnings.push_back(derived_step_note(o, *step));
  return ok_status();
}

}  // namespace vivfarm::deck
