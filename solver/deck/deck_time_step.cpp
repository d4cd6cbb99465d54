#include "solver/deck/deck_time_step.hpp"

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

Status check_time_step(Deck& deck) {
  const Options& o = deck.options;
  if (o.given.count("dtM") > 0) {
    if (const auto cfl = o.given_at.find("CFL"); cfl != o.given_at.end())
      deck.warnings.push_back(text::located(cfl->second.file, cfl->second.line,
                                            "option CFL is ignored: dtM sets the time step, as in MoorDyn"));
    return ok_status();
  }
  if (Expected<CflStep> step = cfl_time_step(deck); !step)
    return text::expected_error(o.section_at.file, o.section_at.line, step.error().message, "none");
  return ok_status();
}

}  // namespace vivfarm::deck
