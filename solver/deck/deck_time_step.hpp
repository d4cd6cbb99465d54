// MoorDyn's time step for a deck without dtM (MoorDyn2.cpp, Init): CFL times the shortest
// line-segment period 2 pi (L/N) sqrt(w/EA), w the line type's mass per length without
// added mass. Points, rods and bodies set no shorter step there. With dtM given, MoorDyn
// ignores CFL. Which step a run takes is the run's step plan (run/step_plan.hpp).
#pragma once

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"

namespace vivfarm::deck {

// The CFL step of a deck, from its line types as they are, and the line that sets it;
// an error (unlocated) when that step would be 0 (a line of Mass/m 0).
struct CflStep {
  double dt = 0;               // s
  const Line* line = nullptr;  // the line whose segments set it
};
Expected<CflStep> cfl_time_step(const Deck& deck);

}  // namespace vivfarm::deck
