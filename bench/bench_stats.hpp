// Order statistics the benchmarks print.
#pragma once

#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

namespace vivfarm::bench {

// The q-quantile (0 <= q <= 1) of v, linear between order statistics: 0 the
// minimum, 0.5 the median (the mean of the middle two for an even count), 1 the maximum.
inline double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

inline double median(std::vector<double> v) { return quantile(std::move(v), 0.5); }

}  // namespace vivfarm::bench
