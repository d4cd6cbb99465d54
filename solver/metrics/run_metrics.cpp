#include "metrics/run_metrics.hpp"

#include <cmath>

namespace vivfarm::metrics {

std::vector<SensorNode> find_sensors(const physics::System& sys, const std::vector<double>& z_targets) {
  std::vector<SensorNode> out;
  const auto& m = sys.model();
  for (double z : z_targets) {
    SensorNode best{-1, -1, z, 0};
    double best_d = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < m.lines.size(); ++k) {
      if (!m.lines[k].is_cable) continue;
      const auto& r = sys.lines()[k].r;
      for (size_t i = 0; i < r.size(); ++i) {
        const double d = std::abs(r[i].z() - z);
        if (d < best_d - 1e-12) {
          best_d = d;
          best = {static_cast<int>(k), static_cast<int>(i), z, r[i].z()};
        }
      }
    }
    out.push_back(best);
  }
  return out;
}

RunMetrics::RunMetrics(std::vector<SensorNode> sensors, double window_a, double window_b)
    : sensors_(std::move(sensors)), ta_(window_a), tb_(window_b) {
  y_min_.assign(sensors_.size(), std::numeric_limits<double>::infinity());
  y_max_.assign(sensors_.size(), -std::numeric_limits<double>::infinity());
  y_now_.assign(sensors_.size(), 0.0);
}

void RunMetrics::sample(double t, const physics::CablePower& p, const physics::System& sys) {
  if (have_prev_) {
    const double h = t - t_prev_;
    e_viv_ += 0.5 * h * (p_prev_.viv + p.viv);
    e_drag_ += 0.5 * h * (p_prev_.drag + p.drag);
  }
  have_prev_ = true;
  t_prev_ = t;
  p_prev_ = p;
  // A small tolerance keeps the window's end sample when t_b is a step boundary.
  const bool in_window = t >= ta_ - 1e-9 && t <= tb_ + 1e-9;
  for (size_t k = 0; k < sensors_.size(); ++k) {
    const auto& s = sensors_[k];
    if (s.line < 0) continue;
    const double y = sys.lines()[static_cast<size_t>(s.line)].r[static_cast<size_t>(s.node)].y();
    y_now_[k] = y;
    if (in_window) {
      y_min_[k] = std::min(y_min_[k], y);
      y_max_[k] = std::max(y_max_[k], y);
    }
  }
}

std::vector<double> RunMetrics::P2P() const {
  std::vector<double> out(sensors_.size(), 0.0);
  for (size_t k = 0; k < out.size(); ++k)
    if (y_max_[k] >= y_min_[k]) out[k] = y_max_[k] - y_min_[k];
  return out;
}

}  // namespace vivfarm::metrics
