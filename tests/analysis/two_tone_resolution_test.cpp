// Two equal tones are resolved (their global wavelet spectrum has two maxima) when their
// frequency ratio exceeds resolvable_frequency_ratio (1.326 for cmor1.5-1.0), and not below.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "analysis/cone_of_influence.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis/morlet_cwt.hpp"
#include "tests/analysis/test_signals.hpp"

namespace vivfarm::analysis {
namespace {

// The time-averaged power (the global wavelet spectrum) of cos(2 pi f1 t) + cos(2 pi r f1 t)
// over the samples outside the cone at the grid's lowest frequency, and the number of its
// local maxima. 100 s with f1 = 2 Hz: at r - 1 = 0.3 the tones beat 60 times, so the
// cross term averages to about 1 % of the peak, under the dips measured at r +- 10 %.
int maxima_of_two_tones(const MorletWavelet& w, double r) {
  const double f1 = 2.0;
  const auto x = analysis_test::sampled(0.0, 0.01, 10001, [&](double t) {
    return analysis_test::tone(1.0, f1, 0.0, t) + analysis_test::tone(1.0, r * f1, 1.0, t);
  });
  const auto f = log_frequency_grid(1.0, 8.0, 64);
  EXPECT_TRUE(f.ok());
  const auto map = wavelet_power(x, *f, w);
  EXPECT_TRUE(map.ok()) << map.error().message;
  const ConeBounds outside = cone_bounds(w, f->front(), x.dt, x.values.size());
  std::vector<double> global(f->size(), 0.0);
  for (std::size_t k = 0; k < f->size(); ++k) {
    for (std::size_t n = outside.first; n < outside.last; ++n) global[k] += map->at(k, n);
    global[k] /= double(outside.last - outside.first);
  }
  int maxima = 0;
  for (std::size_t k = 1; k + 1 < global.size(); ++k)
    if (global[k] > global[k - 1] && global[k] >= global[k + 1]) ++maxima;
  return maxima;
}

TEST(TwoTones, AreResolvedAboveTheStatedRatioAndNotBelowIt) {
  for (const MorletWavelet w : {MorletWavelet{1.5, 1.0}, MorletWavelet{2.0, 1.0}, MorletWavelet{1.5, 2.0}}) {
    const double threshold = resolvable_frequency_ratio(w);
    const double above = 1.0 + 1.1 * (threshold - 1.0);
    const double below = 1.0 + 0.9 * (threshold - 1.0);
    std::printf("cmor%g-%g: threshold ratio %.4f\n", w.bandwidth, w.centre, threshold);
    EXPECT_EQ(maxima_of_two_tones(w, above), 2)
        << "cmor" << w.bandwidth << "-" << w.centre << " ratio " << above;
    EXPECT_EQ(maxima_of_two_tones(w, below), 1)
        << "cmor" << w.bandwidth << "-" << w.centre << " ratio " << below;
  }
}

TEST(TwoTones, AtTheDefaultWaveletTheThresholdIsAThirdApart) {
  // docs/wavelets.md states 1.326: two tones must differ by 33 % in frequency.
  EXPECT_NEAR(resolvable_frequency_ratio(MorletWavelet{1.5, 1.0}), 1.326, 5e-4);
  EXPECT_EQ(maxima_of_two_tones(MorletWavelet{1.5, 1.0}, 1.36), 2);
  EXPECT_EQ(maxima_of_two_tones(MorletWavelet{1.5, 1.0}, 1.29), 1);
}

}  // namespace
}  // namespace vivfarm::analysis
