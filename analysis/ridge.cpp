#include "analysis/ridge.hpp"

#include <algorithm>
#include <cmath>

namespace vivfarm::analysis {

Ridge ridge_of(const WaveletPower& map) {
  Ridge ridge;
  const std::size_t n_freq = map.frequencies.size();
  ridge.frequency.resize(map.n_times);
  ridge.power.resize(map.n_times);
  for (std::size_t j = 0; j < map.n_times; ++j) {
    std::size_t best = 0;
    for (std::size_t k = 1; k < n_freq; ++k)
      if (map.at(k, j) > map.at(best, j)) best = k;
    double f = map.frequencies[best];
    const double p = map.at(best, j);
    if (best > 0 && best + 1 < n_freq && map.at(best - 1, j) > 0 && map.at(best + 1, j) > 0) {
      const double x0 = std::log(map.frequencies[best - 1]);
      const double x1 = std::log(map.frequencies[best]);
      const double x2 = std::log(map.frequencies[best + 1]);
      const double y0 = std::log(map.at(best - 1, j));
      const double y1 = std::log(p);
      const double y2 = std::log(map.at(best + 1, j));
      // Vertex of the parabola through three points with unequal spacing.
      const double d01 = (y1 - y0) / (x1 - x0);
      const double d12 = (y2 - y1) / (x2 - x1);
      const double curvature = (d12 - d01) / (x2 - x0);  // half the second derivative
      if (curvature < 0) {
        const double vertex = 0.5 * (x0 + x1) - d01 / (2.0 * curvature);
        // The vertex lies between the neighbours when the middle point is the maximum.
        f = std::exp(std::clamp(vertex, std::min(x0, x2), std::max(x0, x2)));
      }
    }
    ridge.frequency[j] = f;
    ridge.power[j] = p;
  }
  return ridge;
}

}  // namespace vivfarm::analysis
