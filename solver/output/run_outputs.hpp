// The files a single run writes into RunSettings::out_dir on request:
// MoorDyn-style <deck>.out and <deck>_LineN.out (header row, units row,
// fixed-width rows at the deck's dtOut), and the metric time series CSV.
#pragma once

#include <memory>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/model/model.hpp"
#include "solver/run/simulate.hpp"
#include "solver/run/step_observer.hpp"

namespace vivfarm::run {

Expected<std::vector<std::unique_ptr<run::StepObserver>>> make_run_outputs(
    const deck::Deck& deck, const model::Model& model, const RunSettings& settings,
    const std::vector<run::SensorInfo>& sensors);

}  // namespace vivfarm::run
