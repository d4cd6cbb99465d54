// The ridge of a wavelet power map: at each time, the frequency of maximum power.
//
// The grid maximum is refined by the parabola through ln(power) at it and its two
// neighbours, over ln(frequency): for a tone, ln |psihat(a f0)|^2 is a parabola in
// (f0 a - C), close to one in ln f across three voices, so the refined ridge is far finer
// than the grid (2.2 % between voices at 32 per octave; tests/analysis/ridge_test.cpp).
// A maximum at either end of the grid, or next to a power of zero, is not refined.
#pragma once

#include <vector>

#include "analysis/morlet_cwt.hpp"

namespace vivfarm::analysis {

struct Ridge {
  std::vector<double> frequency;  // Hz, one per column of the power map
  std::vector<double> power;      // signal unit squared, the grid maximum
};

// The map's frequencies must be ascending or descending (as log_frequency_grid makes them).
Ridge ridge_of(const WaveletPower& map);

}  // namespace vivfarm::analysis
