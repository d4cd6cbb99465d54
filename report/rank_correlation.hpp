// Spearman's rank correlation: how monotonically one quantity moves with another over the
// designs, whatever the scale (a log-sampled EA ranks as its exponent does).
#pragma once

#include <vector>

namespace vivfarm::report {

// Ranks 1..n, ties sharing their mean rank.
std::vector<double> ranks(const std::vector<double>& values);

// Pearson's correlation of the ranks of the pairs (a[i], b[i]) where both are finite; NaN
// with fewer than three such pairs or when either side is constant.
double spearman(const std::vector<double>& a, const std::vector<double>& b);

}  // namespace vivfarm::report
