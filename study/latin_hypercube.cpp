#include "study/latin_hypercube.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "study/portable_math.hpp"

namespace vivfarm::study {

std::vector<double> lhs_unit_column(UnitRandom& random, std::uint32_t n) {
  std::vector<std::uint32_t> strata(n);
  std::iota(strata.begin(), strata.end(), 0u);
  random.shuffle(strata);
  const double count = static_cast<double>(n);
  std::vector<double> column(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    const double stratum = static_cast<double>(strata[k]);
    double t = (stratum + random.unit()) / count;
    // Rounding can land exactly on the upper edge (k + u rounds up to k + 1).
    while (std::floor(t * count) > stratum) t = std::nextafter(t, 0.0);
    while (std::floor(t * count) < stratum) t = std::nextafter(t, 1.0);
    column[k] = t;
  }
  return column;
}

double map_to_range(const DesignVariable& variable, double t) {
  if (variable.scale == Scale::Log10) {
    // Uniform in log10 v is uniform in ln v; the portable functions keep the bits
    // machine-independent, and the clamp keeps a last-ulp error inside the range.
    const double lo = portable_log(variable.min);
    const double hi = portable_log(variable.max);
    return std::clamp(portable_exp(lo + (hi - lo) * t), variable.min, variable.max);
  }
  return variable.min + (variable.max - variable.min) * t;
}

SampledDesigns sample_designs(const StudySpec& spec, std::uint64_t seed) {
  UnitRandom random(seed);
  const std::size_t n_vars = spec.variables.size();
  const std::size_t n_designs = static_cast<std::size_t>(spec.n_designs);
  SampledDesigns out;
  out.unit.assign(n_designs, std::vector<double>(n_vars));
  out.values.assign(n_designs, std::vector<double>(n_vars));
  for (std::size_t v = 0; v < n_vars; ++v) {
    const DesignVariable& variable = spec.variables[v];
    std::uint32_t n = static_cast<std::uint32_t>(n_designs);
    if (auto tile = spec.tiles.find(variable.group); !variable.group.empty() && tile != spec.tiles.end()) {
      n = static_cast<std::uint32_t>(tile->second);
    }
    out.names.push_back(variable.name);
    out.strata.push_back(n);
    const std::vector<double> column = lhs_unit_column(random, n);
    for (std::size_t d = 0; d < n_designs; ++d) {
      const double t = column[d % n];
      out.unit[d][v] = t;
      out.values[d][v] = map_to_range(variable, t);
    }
  }
  return out;
}

}  // namespace vivfarm::study
