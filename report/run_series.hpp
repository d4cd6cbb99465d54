// The time series of one run, kept in memory at the run's output times (the deck's dtOut):
// the same quantities as the run's <deck>_metrics.csv (docs/outputs.md), taken the same
// way, for the report's figures and `vivfarm case series`.
#pragma once

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "solver/run/step_observer.hpp"

namespace vivfarm::report {

struct RunSeries {
  std::vector<double> t;                        // s
  std::vector<double> e_viv;                    // J, E_VIV(t): the integral to the previous step (outputs.md)
  std::vector<double> e_drag;                   // J, E_drag(t), signed
  std::vector<double> p_viv;                    // W, sum over cable nodes of F_VIV^y v^y
  std::vector<double> p_drag;                   // W, the same of the Morison drag
  std::vector<double> sensor_z;                 // m, the sensors' requested depths
  std::vector<double> sensor_z0;                // m, depth of each sensor's node at t = 0
  std::vector<std::vector<double>> sensor_y;    // m, [sensor][sample]: y of the sensor's node
  std::vector<int> slider_ids;                  // deck slider ids, deck order
  std::vector<int> slider_points;               // deck point id each slider binds
  std::vector<std::vector<double>> slider_rel;  // m, [slider][sample]: s - s0, the mass against its rod

  std::size_t size() const { return t.size(); }
};

// A run::StepObserver that fills `series` (owned by the caller, who keeps it past the run).
std::unique_ptr<run::StepObserver> record_series(RunSeries& series);

}  // namespace vivfarm::report
