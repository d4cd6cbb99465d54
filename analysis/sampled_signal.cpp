#include "analysis/sampled_signal.hpp"

#include <cmath>

#include "base/text.hpp"

namespace vivfarm::analysis {

Expected<SampledSignal> make_sampled_signal(std::span<const double> times, std::span<const double> values,
                                            const std::string& what) {
  using text::format_real;
  if (times.size() != values.size())
    return Error{what + ": " + std::to_string(times.size()) + " times but " + std::to_string(values.size()) +
                 " values"};
  const std::size_t n = times.size();
  if (n < kMinSamples)
    return Error{what + ": " + std::to_string(n) + (n == 1 ? " sample" : " samples") +
                 ", a wavelet transform needs at least " + std::to_string(kMinSamples)};
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(times[i]))
      return Error{what + ": sample " + std::to_string(i) + " has time " + format_real(times[i]) +
                   ", expected a finite number"};
    if (i > 0 && !(times[i] > times[i - 1]))
      return Error{what + ": sample " + std::to_string(i) + " at t = " + format_real(times[i]) +
                   " s does not come after sample " + std::to_string(i - 1) +
                   " at t = " + format_real(times[i - 1]) + " s; times must increase"};
  }
  const double t0 = times[0];
  const double dt = (times[n - 1] - t0) / static_cast<double>(n - 1);
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double grid = t0 + dt * static_cast<double>(i);
    if (std::abs(times[i] - grid) > kUniformTolerance * dt)
      return Error{what + ": sample " + std::to_string(i) + " at t = " + format_real(times[i]) +
                   " s is off the uniform grid t0 + n dt (t0 = " + format_real(t0) +
                   " s, dt = " + format_real(dt) + " s) by " + format_real(std::abs(times[i] - grid) / dt) +
                   " of a step; a wavelet transform needs evenly spaced samples (within 0.1 % of a step)"};
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(values[i]))
      return Error{what + ": sample " + std::to_string(i) + " at t = " + format_real(times[i]) + " s is " +
                   format_real(values[i]) + ", expected a finite number"};
  }
  return SampledSignal{t0, dt, std::vector<double>(values.begin(), values.end())};
}

}  // namespace vivfarm::analysis
