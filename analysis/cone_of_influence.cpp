#include "analysis/cone_of_influence.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vivfarm::analysis {

double efolding_time(const MorletWavelet& w, double frequency) {
  return std::sqrt(w.bandwidth) * scale_of_frequency(w, frequency);
}

double cone_frequency(const MorletWavelet& w, double distance) {
  if (!(distance > 0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(w.bandwidth) * w.centre / distance;
}

bool in_cone(const MorletWavelet& w, double frequency, double dt, std::size_t n, std::size_t n_samples) {
  const std::size_t steps = std::min(n, n_samples - 1 - n);
  return frequency < cone_frequency(w, dt * static_cast<double>(steps));
}

ConeBounds cone_bounds(const MorletWavelet& w, double frequency, double dt, std::size_t n_samples) {
  if (n_samples == 0) return {};
  // The first sample outside from the start: about tau / dt, then settled by in_cone itself
  // so that the bounds and in_cone never disagree by a rounding.
  const double tau_steps = efolding_time(w, frequency) / dt;
  const std::size_t middle = (n_samples - 1) / 2;  // the sample farthest from both ends
  if (in_cone(w, frequency, dt, middle, n_samples)) return {0, 0};
  auto first = static_cast<std::size_t>(std::clamp(std::ceil(tau_steps), 0.0, static_cast<double>(middle)));
  while (first > 0 && !in_cone(w, frequency, dt, first - 1, n_samples)) --first;
  while (in_cone(w, frequency, dt, first, n_samples)) ++first;
  // Symmetric: n and n_samples - 1 - n are as far from their nearer end.
  return {first, n_samples - first};
}

}  // namespace vivfarm::analysis
