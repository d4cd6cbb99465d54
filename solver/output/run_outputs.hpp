// The files a single run writes into a folder on request: MoorDyn-style <deck>.out and
// <deck>_LineN.out (header row, units row, fixed-width rows at the deck's dtOut), and the
// metric time series CSV. The caller makes them and passes them to run::simulate as one
// run::StepObserver. Nothing is made before the run starts (on_start): then the deck's
// channels and line flags are checked, and only if all can be written is the folder made and
// every file opened; a refusal refuses the run, naming what and why.
#pragma once

#include <filesystem>
#include <memory>

#include "solver/run/step_observer.hpp"

namespace vivfarm::output {

// metric_series: also <deck>_metrics.csv (docs/outputs.md).
std::unique_ptr<run::StepObserver> open_run_outputs(std::filesystem::path dir, bool metric_series);

}  // namespace vivfarm::output
