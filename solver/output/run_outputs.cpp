#include "output/run_outputs.hpp"

namespace vivfarm::solver {

Expected<std::vector<std::unique_ptr<StepObserver>>> make_run_outputs(
    const deck::Deck&, const model::Model&, const RunSettings&, const std::vector<SensorInfo>&) {
  return Error{"output files are not available in this build"};
}

}  // namespace vivfarm::solver
