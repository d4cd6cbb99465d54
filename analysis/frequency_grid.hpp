// The frequencies a wavelet spectrum is computed at: log-spaced from fmin to fmax, both
// included, with at least `voices` frequencies per octave.
#pragma once

#include <vector>

#include "base/expected.hpp"

namespace vivfarm::analysis {

inline constexpr int kMaxVoices = 1024;
inline constexpr int kMaxFrequencies = 20000;

// f_k = fmin (fmax / fmin)^(k / K), k = 0..K, with K = ceil(voices log2(fmax / fmin)): the
// ratio of neighbours is 2^(1/voices) or a little less, so that fmax is on the grid. Errors:
// fmin not finite or <= 0, fmax not finite or <= fmin, voices outside 1..kMaxVoices, more
// than kMaxFrequencies frequencies. Ascending.
Expected<std::vector<double>> log_frequency_grid(double fmin, double fmax, int voices);

}  // namespace vivfarm::analysis
