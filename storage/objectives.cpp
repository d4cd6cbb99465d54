#include "objectives.hpp"

#include <cmath>
#include <limits>

namespace vivfarm::storage {

const std::vector<std::string>& default_objective_names() {
  static const std::vector<std::string> names{"abs_E_drag", "abs_E_VIV", "P2P1", "P2P2", "P2P3"};
  return names;
}

Objectives objectives_of(const CaseMetrics& m) {
  return {std::abs(m.e_drag), std::abs(m.e_viv), m.p2p[0], m.p2p[1], m.p2p[2]};
}

double normalised_percent(double value, double reference) {
  if (!std::isfinite(value) || !std::isfinite(reference) || reference == 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return (value - reference) / std::abs(reference) * 100.0;
}

}  // namespace vivfarm::storage
