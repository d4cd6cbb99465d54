// Signals with known wavelet transforms, sampled on a uniform grid, for the analysis tests.
#pragma once

#include <cmath>
#include <cstddef>
#include <functional>
#include <numbers>
#include <vector>

#include "analysis/sampled_signal.hpp"

namespace vivfarm::analysis_test {

// x(t0 + n dt) for n = 0..n_samples-1.
inline analysis::SampledSignal sampled(double t0, double dt, std::size_t n_samples,
                                       const std::function<double(double)>& x) {
  analysis::SampledSignal s;
  s.t0 = t0;
  s.dt = dt;
  s.values.resize(n_samples);
  for (std::size_t n = 0; n < n_samples; ++n) s.values[n] = x(t0 + dt * static_cast<double>(n));
  return s;
}

inline double tone(double amplitude, double frequency, double phase, double t) {
  return amplitude * std::cos(2.0 * std::numbers::pi * frequency * t + phase);
}

}  // namespace vivfarm::analysis_test
