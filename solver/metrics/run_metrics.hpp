// The paper's metrics (Eqs. 4-8), accumulated at every solver step:
// E_VIV, E_drag by the trapezoid rule over the cable's y-power, and the
// peak-to-peak y displacement of the sensing nodes over a time window.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "solver/physics/system.hpp"

namespace vivfarm::metrics {

struct SensorNode {
  int line = 0;         // index into Model::lines
  int node = 0;         // node index in that line
  double z_target = 0;  // m
  double z0 = 0;        // m, node depth at t = 0
};

// The cable node nearest each target depth at t = 0: on ties the first in line order, free
// nodes before fixed ends.
std::vector<SensorNode> find_sensors(const physics::System& sys, const std::vector<double>& z_targets);

// Why each sensor that cannot measure anything cannot (none when all can): its depth lies
// outside the cable's vertical extent at t = 0, or its nearest node is an end held by a
// fixed point or rod.
std::vector<std::string> sensor_problems(const physics::System& sys, const std::vector<SensorNode>& sensors);

class RunMetrics {
 public:
  RunMetrics(std::vector<SensorNode> sensors, double window_a, double window_b);

  // One sample per accepted step: time, cable y-power at that time, and the
  // system's kinematics at that time (sys.lines()[*].r must be current).
  void sample(double t, const physics::CablePower& p, const physics::System& sys);

  double E_VIV() const { return e_viv_; }                // J
  double E_drag() const { return e_drag_; }              // J
  std::vector<double> P2P() const;                       // m, per sensor
  double sensor_y(size_t k) const { return y_now_[k]; }  // m, at the last sample
  const std::vector<SensorNode>& sensors() const { return sensors_; }

 private:
  std::vector<SensorNode> sensors_;
  double ta_, tb_;
  bool have_prev_ = false;
  double t_prev_ = 0;
  physics::CablePower p_prev_;
  double e_viv_ = 0, e_drag_ = 0;
  std::vector<double> y_min_, y_max_, y_now_;
};

}  // namespace vivfarm::metrics
