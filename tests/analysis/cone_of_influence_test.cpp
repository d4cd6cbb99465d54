// The cone of influence: where it lies (sqrt(B) C / f from either end, so half as wide at
// twice the frequency) and what it means: a spike at the record's start gives power that
// has fallen by e^-2 exactly at the cone's edge, and a tone cut off by the start keeps
// (1 + erf(d / tau)) / 2 of its amplitude at a distance d, 92 % at the edge.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <numbers>
#include <vector>

#include "analysis/cone_of_influence.hpp"
#include "analysis/morlet_cwt.hpp"
#include "tests/analysis/test_signals.hpp"

namespace vivfarm::analysis {
namespace {

const MorletWavelet kDefault{1.5, 1.0};

TEST(ConeOfInfluence, LiesSqrtBScalesFromEitherEndAndNarrowsWithFrequency) {
  const double dt = 0.01;
  const std::size_t n = 2001;  // 20 s
  // f = 1 Hz: tau = sqrt(1.5) = 1.2247 s, 122.47 steps: samples 123 .. 1877 are outside.
  const ConeBounds one = cone_bounds(kDefault, 1.0, dt, n);
  EXPECT_EQ(one.first, 123u);
  EXPECT_EQ(one.last, 1878u);
  EXPECT_TRUE(one.contains(122));
  EXPECT_FALSE(one.contains(123));
  EXPECT_FALSE(one.contains(1877));
  EXPECT_TRUE(one.contains(1878));
  // Symmetric about the middle, and half as wide at twice the frequency.
  EXPECT_EQ(one.first, n - one.last);
  const ConeBounds two = cone_bounds(kDefault, 2.0, dt, n);
  EXPECT_EQ(two.first, 62u);  // 61.24 steps
  EXPECT_EQ(two.first, n - two.last);
  // B sets the width: sqrt(4) / sqrt(1.5) times wider at B = 4.
  EXPECT_EQ(cone_bounds(MorletWavelet{4.0, 1.0}, 1.0, dt, n).first, 200u);
  EXPECT_NEAR(efolding_time(MorletWavelet{2.0, 1.0}, 0.5), 2.0 * std::sqrt(2.0), 1e-15);
  // The whole record in the cone: nothing outside.
  const ConeBounds none = cone_bounds(kDefault, 0.1, dt, n);  // tau = 12.2 s > 10 s
  EXPECT_EQ(none.first, none.last);
  EXPECT_TRUE(none.contains(1000));
}

TEST(ConeOfInfluence, SpikePowerFallsByEToTheMinusTwoAtTheConesEdge) {
  // x = a unit sample at n = 0. W_n = (dt / a) psi(n dt / a): |W_n|^2 / |W_0|^2 =
  // exp(-2 (n dt)^2 / (B a^2)) = exp(-2 (n dt / tau)^2).
  const double dt = 0.01;
  auto x = analysis_test::sampled(0.0, dt, 4001, [](double) { return 0.0; });
  x.values[0] = 1.0;
  const double f = 2.0;
  CwtOptions keep;
  keep.subtract_mean = false;
  const auto w = wavelet_transform(x, std::vector<double>{f}, kDefault, keep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  const double a = scale_of_frequency(kDefault, f);
  const double tau = efolding_time(kDefault, f);
  EXPECT_NEAR(std::abs(w->at(0, 0)), dt / a / std::sqrt(std::numbers::pi * kDefault.bandwidth), 1e-12);
  const double p0 = std::norm(w->at(0, 0));
  for (std::size_t n = 1; double(n) < 3 * tau / dt; ++n) {
    const double d = dt * double(n);
    ASSERT_NEAR(std::norm(w->at(0, n)) / p0, std::exp(-2 * (d / tau) * (d / tau)), 1e-9) << "d " << d;
  }
  const ConeBounds outside = cone_bounds(kDefault, f, dt, x.values.size());
  EXPECT_GT(std::norm(w->at(0, outside.first - 1)) / p0, std::exp(-2.0));
  EXPECT_LE(std::norm(w->at(0, outside.first)) / p0, std::exp(-2.0));
}

TEST(ConeOfInfluence, AToneCutOffByTheStartKeepsTheErfProfile) {
  // x = cos(2 pi f t) from t = 0 on (zeros before), seen at its own frequency f = C / a.
  // Exactly: the transform is the definition summed over the samples,
  // W_n = (dt / a) sum_m x_m conj(psi((m - n) dt / a)). In the continuum its positive-
  // frequency half is (1/2) e^(i phi) (1 + erf(d / tau)) / 2, the Gaussian window's part
  // inside the record, so the amplitude 1/2 is 92 % there at the cone's edge d = tau. The
  // negative-frequency half, cut off by the edge, adds at most (1/2) (pi B)^(-1/2)
  // e^(-(d/tau)^2) / (4 pi C) = 0.0183 e^(-(d/tau)^2) (the tail of a Gaussian times
  // e^(-4 pi i C u)), and the first sample's full weight dt (a trapezoid would give it half)
  // up to (dt / a) |psi| / 4 = 0.0023 e^(-(d/tau)^2): 0.021 e^(-(d/tau)^2) in all, the
  // edge taken at -dt / 2.
  const double dt = 0.01;
  const double f = 2.0;
  const auto x =
      analysis_test::sampled(0.0, dt, 4001, [&](double t) { return analysis_test::tone(1.0, f, 0.0, t); });
  CwtOptions keep;
  keep.subtract_mean = false;
  const auto w = wavelet_transform(x, std::vector<double>{f}, kDefault, keep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  const double a = scale_of_frequency(kDefault, f);
  const double tau = efolding_time(kDefault, f);
  double worst_sum = 0, worst_profile = 0;  // the latter as a fraction of its bound
  for (std::size_t n = 0; double(n) < 3 * tau / dt; ++n) {
    std::complex<double> direct = 0;
    for (std::size_t m = 0; m < x.values.size(); ++m)
      direct += x.values[m] * std::conj(morlet_wavelet(kDefault, dt * (double(m) - double(n)) / a));
    direct *= dt / a;
    worst_sum = std::max(worst_sum, std::abs(w->at(0, n) - direct));
    const double d = dt * double(n);
    const double profile = 0.25 * (1 + std::erf((d + 0.5 * dt) / tau));
    const double bound = 0.021 * std::exp(-(d / tau) * (d / tau));
    worst_profile = std::max(worst_profile, std::abs(std::abs(w->at(0, n)) - profile) / bound);
  }
  std::printf("cut tone: |W - direct sum| <= %.1e; off the erf profile by at most %.2f of the bound\n",
              worst_sum, worst_profile);
  EXPECT_LT(worst_sum, 1e-13);
  EXPECT_LT(worst_profile, 1.0);
  const ConeBounds outside = cone_bounds(kDefault, f, dt, x.values.size());
  EXPECT_NEAR(std::abs(w->at(0, outside.first)) / 0.5, 0.5 * (1 + std::erf(1.0)),
              0.021 * std::exp(-1.0) / 0.5);
}

TEST(ConeOfInfluence, PerTimeFrequencyOfTheMapAgreesWithTheBoundsAtEverySample) {
  // The map's cone per column, sqrt(B) C / d with d the distance to the nearer end, marks
  // the same (frequency, sample) pairs as cone_bounds, on every stride-th sample too.
  const double dt = 0.01;
  const auto x =
      analysis_test::sampled(2.0, dt, 1001, [](double t) { return analysis_test::tone(1.0, 3.0, 0.0, t); });
  const std::vector<double> f{0.3, 0.5, 1.0, 2.0, 3.0, 7.0, 20.0};
  for (std::size_t stride : {std::size_t{1}, std::size_t{7}}) {
    const auto map = wavelet_power(x, f, kDefault, {}, stride);
    ASSERT_TRUE(map.ok()) << map.error().message;
    ASSERT_EQ(map->cone_frequency.size(), map->n_times);
    EXPECT_TRUE(std::isinf(map->cone_frequency.front()));  // the first sample: d = 0
    for (std::size_t k = 0; k < f.size(); ++k) {
      const ConeBounds outside = cone_bounds(kDefault, f[k], dt, x.values.size());
      for (std::size_t j = 0; j < map->n_times; ++j)
        ASSERT_EQ(map->in_cone(k, j), outside.contains(j * stride)) << f[k] << " Hz, column " << j;
    }
  }
  const auto map = wavelet_power(x, f, kDefault);
  ASSERT_TRUE(map.ok());
  EXPECT_TRUE(std::isinf(map->cone_frequency.back()));
  // Sample 250: 2.5 s from the start, 7.5 s from the end: sqrt(1.5) / 2.5 = 0.4899 Hz.
  EXPECT_NEAR(map->cone_frequency[250], std::sqrt(1.5) / 2.5, 1e-12);
  EXPECT_TRUE(map->in_cone(0, 250));   // 0.3 Hz
  EXPECT_FALSE(map->in_cone(1, 250));  // 0.5 Hz
  // The middle sample is farthest: the cone's lowest frequency there, sqrt(1.5) / 5 Hz.
  EXPECT_NEAR(map->cone_frequency[500], std::sqrt(1.5) / 5.0, 1e-12);
}

}  // namespace
}  // namespace vivfarm::analysis
