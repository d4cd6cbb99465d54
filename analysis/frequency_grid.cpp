#include "analysis/frequency_grid.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "base/text.hpp"

namespace vivfarm::analysis {

Expected<std::vector<double>> log_frequency_grid(double fmin, double fmax, int voices) {
  using text::format_real;
  if (!std::isfinite(fmin) || fmin <= 0)
    return Error{"frequency grid: fmin must be a finite number > 0 Hz, got " + format_real(fmin)};
  if (!std::isfinite(fmax) || fmax <= fmin)
    return Error{"frequency grid: fmax must be a finite number above fmin = " + format_real(fmin) +
                 " Hz, got " + format_real(fmax)};
  if (voices < 1 || voices > kMaxVoices)
    return Error{"frequency grid: voices per octave must be from 1 to " + std::to_string(kMaxVoices) +
                 ", got " + std::to_string(voices)};
  const double octaves = std::log2(fmax / fmin);
  // 1e-9: a ratio that is a whole number of octaves (fmax = 4 fmin) stays exact.
  const double intervals = std::ceil(voices * octaves - 1e-9);
  if (intervals + 1 > kMaxFrequencies)
    return Error{"frequency grid: " + format_real(fmin) + " to " + format_real(fmax) + " Hz at " +
                 std::to_string(voices) + " voices per octave is " + format_real(intervals + 1) +
                 " frequencies, more than " + std::to_string(kMaxFrequencies) +
                 "; narrow the range or use fewer voices"};
  const int k_max = std::max(1, static_cast<int>(intervals));
  std::vector<double> f(static_cast<std::size_t>(k_max) + 1);
  for (int k = 0; k <= k_max; ++k)
    f[static_cast<std::size_t>(k)] = fmin * std::pow(fmax / fmin, double(k) / k_max);
  f.front() = fmin;
  f.back() = fmax;
  return f;
}

}  // namespace vivfarm::analysis
