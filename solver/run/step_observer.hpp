// Something that watches a run at its output times (files, series, progress).
// Called outside the stepping of the physics, never inside an evaluation.
#pragma once

#include "base/expected.hpp"
#include "solver/metrics/run_metrics.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::run {

class StepObserver {
 public:
  virtual ~StepObserver() = default;
  // sys holds the evaluation at (t, x): kinematics, forces, cable power.
  virtual void on_sample(double t, const physics::System& sys, const physics::StateVec& x,
                         const metrics::RunMetrics& metrics) = 0;
  // After the last sample; an error (a file that could not be written) is the caller's to report.
  virtual Status finish() { return ok_status(); }
};

}  // namespace vivfarm::run
