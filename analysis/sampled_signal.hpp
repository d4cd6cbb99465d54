// A uniformly sampled real signal, checked once where it enters the analysis: the times a
// CSV gives must be finite, strictly increasing and evenly spaced, the values finite.
#pragma once

#include <cstddef>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"

namespace vivfarm::analysis {

struct SampledSignal {
  double t0 = 0;               // s, time of values[0]
  double dt = 0;               // s, > 0: sample n is at t0 + n dt
  std::vector<double> values;  // the signal's unit, at least kMinSamples

  double t_end() const { return t0 + dt * static_cast<double>(values.size() - 1); }  // s
};

// Fewer samples leave no time outside the cone of influence at any frequency up to Nyquist.
inline constexpr std::size_t kMinSamples = 8;

// A time may differ from the uniform grid t0 + n dt (dt from the first and last times) by
// at most this fraction of dt: metric-series CSVs print times to 10 significant digits,
// 1e-5 of a 1 ms step at t = 100 s, and a 0.1 % jitter is far below any wavelet's width.
inline constexpr double kUniformTolerance = 1e-3;

// `what` names the source in errors ("metrics.csv column y_z-5"). Errors name the first bad
// sample by index (from 0) and time.
Expected<SampledSignal> make_sampled_signal(std::span<const double> times, std::span<const double> values,
                                            const std::string& what);

}  // namespace vivfarm::analysis
