#include "solver/metrics/run_metrics.hpp"

#include <cmath>
#include <cstdio>
#include <string>

namespace vivfarm::metrics {

namespace {

// True when node `node` of line `k` is an end held by a fixed point or a fixed rod.
bool node_is_fixed(const model::Model& m, size_t k, int node) {
  const auto& line = m.lines[k];
  if (node != 0 && node != line.n_segs) return false;
  const model::EndRef& end = node == 0 ? line.end_a : line.end_b;
  if (end.on_rod()) return !m.rods[static_cast<size_t>(end.index)].free;
  return end.kind == model::EndRef::Kind::FixedPoint;
}

std::string metres(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

}  // namespace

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
        // Nearer, or as near and free where the node so far is a fixed end.
        const bool tie_freer = std::abs(d - best_d) <= 1e-12 && best.line >= 0 &&
                               node_is_fixed(m, static_cast<size_t>(best.line), best.node) &&
                               !node_is_fixed(m, k, static_cast<int>(i));
        if (d < best_d - 1e-12 || tie_freer) {
          best_d = d;
          best = {static_cast<int>(k), static_cast<int>(i), z, r[i].z()};
        }
      }
    }
    out.push_back(best);
  }
  return out;
}

std::vector<std::string> sensor_problems(const physics::System& sys, const std::vector<SensorNode>& sensors) {
  const auto& m = sys.model();
  double z_lo = std::numeric_limits<double>::infinity(), z_hi = -z_lo;
  for (size_t k = 0; k < m.lines.size(); ++k) {
    if (!m.lines[k].is_cable) continue;
    for (const auto& r : sys.lines()[k].r) {
      z_lo = std::min(z_lo, r.z());
      z_hi = std::max(z_hi, r.z());
    }
  }
  std::vector<std::string> out;
  for (const SensorNode& s : sensors) {
    if (s.line < 0) continue;  // no cable line: nothing to measure, P2P stays 0
    const std::string at = "sensor at z = " + metres(s.z_target) + " m: ";
    const auto k = static_cast<size_t>(s.line);
    if (s.z_target < z_lo - 1e-9 || s.z_target > z_hi + 1e-9)
      out.push_back(at + "outside the cable, which spans z = " + metres(z_lo) + " to " + metres(z_hi) +
                    " m at t = 0");
    else if (node_is_fixed(m, k, s.node))
      out.push_back(at + "the nearest cable node (line " + std::to_string(m.lines[k].deck_id) + " node " +
                    std::to_string(s.node) + ", z = " + metres(s.z0) +
                    " m) is held fixed, so its peak-to-peak would be 0; choose a depth nearer a free node");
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
