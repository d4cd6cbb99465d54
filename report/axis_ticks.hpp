// Axis ranges and tick marks at round numbers (1, 2 or 5 times a power of ten).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace vivfarm::report {

// The range of the finite values of `values` and `include`, padded by `pad` of its width on
// each side; a single value v gets v +- max(|v| / 20, 0.5 ...) so that it has a width. (0, 1)
// when there is no finite value.
std::pair<double, double> padded_range(const std::vector<double>& values, const std::vector<double>& include,
                                       double pad);

// About `target` ticks at round numbers within [lo, hi], ascending.
std::vector<double> round_ticks(double lo, double hi, int target);

// The ticks' labels, one format for the whole axis: as few digits as tell them apart, in a
// short exponent form ("2.5e-5") when the largest is at least 1e5 or below 1e-3; 0 as "0".
std::vector<std::string> tick_labels(const std::vector<double>& ticks);

}  // namespace vivfarm::report
