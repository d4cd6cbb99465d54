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

SampledColumns::SampledColumns(const StudySpec& spec, std::uint64_t seed)
    : variables_(spec.variables), designs_(static_cast<std::size_t>(spec.n_designs)) {
  UnitRandom random(seed);
  for (const DesignVariable& variable : spec.variables) {
    std::uint32_t n = static_cast<std::uint32_t>(designs_);
    if (auto tile = spec.tiles.find(variable.group); !variable.group.empty() && tile != spec.tiles.end()) {
      n = static_cast<std::uint32_t>(tile->second);
    }
    columns_.push_back(lhs_unit_column(random, n));
  }
}

double SampledColumns::value(std::size_t d, std::size_t v) const {
  return map_to_range(variables_[v], unit(d, v));
}

SampledDesigns sample_designs(const StudySpec& spec, std::uint64_t seed) {
  const SampledColumns columns(spec, seed);
  const std::size_t n_vars = columns.variables();
  const std::size_t n_designs = columns.designs();
  SampledDesigns out;
  out.unit.assign(n_designs, std::vector<double>(n_vars));
  out.values.assign(n_designs, std::vector<double>(n_vars));
  for (std::size_t v = 0; v < n_vars; ++v) {
    out.names.push_back(spec.variables[v].name);
    out.strata.push_back(columns.strata(v));
    for (std::size_t d = 0; d < n_designs; ++d) {
      out.unit[d][v] = columns.unit(d, v);
      out.values[d][v] = columns.value(d, v);
    }
  }
  return out;
}

}  // namespace vivfarm::study
