#include "results/objectives.hpp"

#include <cmath>
#include <limits>

namespace vivfarm::results {

Objectives objectives_of(const storage::CaseMetrics& m) {
  Objectives j{std::abs(m.e_drag), std::abs(m.e_viv)};
  j.insert(j.end(), m.p2p.begin(), m.p2p.end());
  return j;
}

double normalised_percent(double value, double reference) {
  if (!std::isfinite(value) || !std::isfinite(reference) || reference == 0.0) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return (value - reference) / std::abs(reference) * 100.0;
}

}  // namespace vivfarm::results
