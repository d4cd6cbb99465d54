// Something that watches a run at its output times (files, series, progress), passed to
// run::simulate by its caller, which owns it. Called outside the stepping of the physics,
// never inside an evaluation.
#pragma once

#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/deck/deck.hpp"
#include "solver/metrics/run_metrics.hpp"
#include "solver/model/model.hpp"
#include "solver/physics/system.hpp"
#include "solver/run/sensor_info.hpp"

namespace vivfarm::run {

// What a run knows when it starts stepping; valid during on_start only.
struct RunStart {
  const deck::Deck& deck;
  const model::Model& model;               // the model the run steps
  const std::vector<SensorInfo>& sensors;  // the P2P sensors, in RunSettings::sensor_z's order
};

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // Once, before the first sample. An error (a channel it cannot write, a file it cannot
  // make) refuses the run before it steps; `notes` takes what the run should warn of.
  virtual Status on_start(const RunStart& start, std::vector<std::string>& notes) {
    (void)start;
    (void)notes;
    return ok_status();
  }
  // sys holds the evaluation at (t, x): kinematics, forces, cable power.
  virtual void on_sample(double t, const physics::System& sys, const physics::StateVec& x,
                         const metrics::RunMetrics& metrics) = 0;
  // After the last sample: what could not be written (a full disk), one message each, for
  // the caller to report (RunResult::output_errors).
  virtual std::vector<std::string> finish() { return {}; }
};

}  // namespace vivfarm::run
