// The Morlet wavelet: its Fourier pair, the scale/frequency relation, the bandwidth and the
// two-tone threshold, against closed forms and an independent quadrature.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>

#include "analysis/morlet.hpp"

namespace vivfarm::analysis {
namespace {

const MorletWavelet kDefault{1.5, 1.0};

TEST(Morlet, FourierTransformIsTheQuadratureOfTheWavelet) {
  // psihat(v) = integral psi(u) exp(-2 pi i v u) du, by the trapezoid rule on [-12, 12]
  // (the envelope is exp(-96) there); closed form exp(-pi^2 B (v - C)^2).
  for (const MorletWavelet w : {kDefault, MorletWavelet{2.0, 0.8}, MorletWavelet{0.7, 1.3}}) {
    for (double v : {-0.5, 0.0, 0.5, 0.9, 1.0, 1.2, 2.0}) {
      std::complex<double> sum = 0;
      const int n = 24000;
      const double du = 24.0 / n;
      for (int i = 0; i <= n; ++i) {
        const double u = -12.0 + du * i;
        const double weight = (i == 0 || i == n) ? 0.5 : 1.0;
        sum += weight * morlet_wavelet(w, u) * std::polar(1.0, -2.0 * std::numbers::pi * v * u);
      }
      sum *= du;
      EXPECT_NEAR(sum.real(), morlet_fourier(w, v), 1e-12)
          << "B " << w.bandwidth << " C " << w.centre << " v " << v;
      EXPECT_NEAR(sum.imag(), 0.0, 1e-12);
    }
  }
}

TEST(Morlet, PeaksAtOneAtTheCentreFrequencyAndFallsByEAtOneOverPiSqrtB) {
  EXPECT_DOUBLE_EQ(morlet_fourier(kDefault, 1.0), 1.0);
  const double d = 1.0 / (std::numbers::pi * std::sqrt(kDefault.bandwidth));
  EXPECT_NEAR(morlet_fourier(kDefault, 1.0 + d), std::exp(-1.0), 1e-15);
  EXPECT_NEAR(morlet_fourier(kDefault, 1.0 - d), std::exp(-1.0), 1e-15);
}

TEST(Morlet, ScaleAndFrequencyAreCOverEachOther) {
  const MorletWavelet w{2.0, 0.8};
  EXPECT_DOUBLE_EQ(scale_of_frequency(w, 4.0), 0.2);
  EXPECT_DOUBLE_EQ(frequency_of_scale(w, 0.2), 4.0);
  EXPECT_DOUBLE_EQ(scale_of_frequency(kDefault, 0.5), 2.0);
}

TEST(Morlet, RelativeBandwidthIsThePowerGaussiansStandardDeviation) {
  // |psihat(a f)|^2 = exp(-2 pi^2 B C^2 (f / f_a - 1)^2): sigma = 1 / (2 pi C sqrt(B)).
  EXPECT_NEAR(relative_bandwidth(kDefault), 0.12995, 1e-5);
  const double sigma = relative_bandwidth(kDefault);
  const double p = morlet_fourier(kDefault, 1.0 + sigma);
  EXPECT_NEAR(p * p, std::exp(-0.5), 1e-12);
}

TEST(Morlet, TwoToneThresholdMatchesAnIndependentBisection) {
  // Reference: bisection on f2 / f1 of the number of maxima of the sum of the two tones'
  // |psihat|^2 over a 200001-point scale grid, in numpy (docs/wavelets.md, "Resolution").
  EXPECT_NEAR(resolvable_frequency_ratio(kDefault), 1.32617, 2e-4);
  EXPECT_NEAR(resolvable_frequency_ratio(MorletWavelet{2.0, 1.0}), 1.27691, 2e-4);
  EXPECT_NEAR(resolvable_frequency_ratio(MorletWavelet{1.5, 2.0}), 1.15004, 2e-4);
}

TEST(Morlet, RefusesShapesThatRespondToAConstant) {
  EXPECT_TRUE(make_morlet(1.5, 1.0).ok());
  EXPECT_TRUE(make_morlet(0.5, 1.0).ok());  // B C^2 = 0.5: psihat(0) = 0.7 %
  const auto low = make_morlet(0.4, 1.0);   // B C^2 = 0.4: psihat(0) = 1.9 %
  ASSERT_FALSE(low.ok());
  EXPECT_NE(low.error().message.find("0.467"), std::string::npos) << low.error().message;
  EXPECT_FALSE(make_morlet(0.0, 1.0).ok());
  EXPECT_FALSE(make_morlet(1.5, -1.0).ok());
  EXPECT_FALSE(make_morlet(std::nan(""), 1.0).ok());
  EXPECT_FALSE(make_morlet(1.5, INFINITY).ok());
}

}  // namespace
}  // namespace vivfarm::analysis
