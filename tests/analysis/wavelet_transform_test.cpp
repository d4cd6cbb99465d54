// The transform's contract: its refusals, the mean and the zero padding, no wrap-around,
// linearity, and the power map as the squared modulus of the coefficients.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include "analysis/morlet_cwt.hpp"
#include "tests/analysis/test_signals.hpp"

namespace vivfarm::analysis {
namespace {

using analysis_test::sampled;
using analysis_test::tone;
const MorletWavelet kDefault{1.5, 1.0};

std::string refusal(const SampledSignal& x, const std::vector<double>& f) {
  const auto w = wavelet_transform(x, f, kDefault);
  return w.ok() ? std::string("accepted") : w.error().message;
}

TEST(WaveletTransform, RefusesFrequenciesAboveNyquistOrTooLowForTheRecord) {
  const auto x = sampled(0.0, 0.01, 1001, [](double t) { return tone(1, 3, 0, t); });  // 10 s, Nyquist 50 Hz
  EXPECT_EQ(refusal(x, {50.0}), "accepted");
  EXPECT_NE(refusal(x, {1.0, 50.5}).find("above the Nyquist frequency 50 Hz"), std::string::npos)
      << refusal(x, {50.5});
  // tau = sqrt(1.5) / f is more than 5 s below f = 0.245 Hz.
  EXPECT_EQ(refusal(x, {0.25}), "accepted");
  const std::string low = refusal(x, {0.2, 1.0});
  EXPECT_NE(low.find("cone of influence covers every sample"), std::string::npos) << low;
  EXPECT_NE(low.find("0.2449"), std::string::npos) << low;
  EXPECT_NE(refusal(x, {}).find("no frequencies"), std::string::npos);
  EXPECT_NE(refusal(x, {1.0, -2.0}).find("frequency 1 is -2"), std::string::npos) << refusal(x, {1.0, -2.0});
  EXPECT_NE(refusal(x, {std::nan("")}), "accepted");
  EXPECT_FALSE(wavelet_power(x, std::vector<double>{1.0}, kDefault, {}, 0).ok());
}

TEST(WaveletTransform, OfAConstantIsZeroWithTheMeanTakenOutAndAnEdgeStepWithout) {
  const auto x = sampled(0.0, 0.01, 2001, [](double) { return 3.0; });
  const std::vector<double> f{1.0};
  const auto without_mean = wavelet_transform(x, f, kDefault);
  ASSERT_TRUE(without_mean.ok());
  for (std::size_t n = 0; n < x.values.size(); ++n) ASSERT_LT(std::abs(without_mean->at(0, n)), 1e-14);
  CwtOptions keep;
  keep.subtract_mean = false;
  const auto with_mean = wavelet_transform(x, f, kDefault, keep);
  ASSERT_TRUE(with_mean.ok());
  // At the first sample the zeros before it make a step of 3: W_0 = (dt / a) sum_m 3
  // conj(psi(m dt / a)), of order 3 D(pi C sqrt(B)) / sqrt(pi) = 0.23 (D: Dawson's
  // integral), summed here as the definition says.
  const double a = scale_of_frequency(kDefault, 1.0);
  std::complex<double> edge = 0;
  for (std::size_t m = 0; m < x.values.size(); ++m)
    edge += 3.0 * std::conj(morlet_wavelet(kDefault, 0.01 * double(m) / a));
  edge *= 0.01 / a;
  EXPECT_GT(std::abs(edge), 0.2);
  EXPECT_LT(std::abs(with_mean->at(0, 0) - edge), 1e-13);
  // In the middle, 10 s from the ends, only psihat(0) = exp(-pi^2 B C^2) = 3.8e-7 of it.
  EXPECT_NEAR(std::abs(with_mean->at(0, 1000)), 3.0 * std::exp(-M_PI * M_PI * 1.5), 1e-9);
}

TEST(WaveletTransform, PaddingLeavesNoWrapAroundFromTheEndToTheStart) {
  // A spike on the last sample: W_n = (dt / a) psi((t_n - t_end) / a) (the spike test in
  // cone_of_influence_test.cpp) on every sample. A circular convolution too short would add
  // the spike's wavelet wrapped round onto the first samples.
  const double dt = 0.01;
  auto x = sampled(0.0, dt, 1000, [](double) { return 0.0; });
  x.values.back() = 1.0;
  CwtOptions keep;
  keep.subtract_mean = false;
  const std::vector<double> f{0.25, 1.0, 10.0};
  const auto w = wavelet_transform(x, f, kDefault, keep);
  ASSERT_TRUE(w.ok()) << w.error().message;
  for (std::size_t k = 0; k < f.size(); ++k) {
    const double a = scale_of_frequency(kDefault, f[k]);
    const double peak = dt / a / std::sqrt(M_PI * kDefault.bandwidth);
    for (std::size_t n = 0; n < x.values.size(); ++n) {
      const std::complex<double> expected = dt / a * morlet_wavelet(kDefault, dt * (double(n) - 999.0) / a);
      ASSERT_LT(std::abs(w->at(k, n) - expected), 1e-12 * peak) << f[k] << " Hz, sample " << n;
    }
  }
}

TEST(WaveletTransform, IsLinearAndShiftsWithTheSignal) {
  const auto a = sampled(0.0, 0.02, 1500, [](double t) { return tone(1.0, 1.3, 0.2, t); });
  const auto b = sampled(0.0, 0.02, 1500, [](double t) { return tone(0.3, 4.0, 1.0, t) + 0.1 * t; });
  auto sum = a;
  for (std::size_t n = 0; n < sum.values.size(); ++n) sum.values[n] = 2.0 * a.values[n] - 3.0 * b.values[n];
  const std::vector<double> f{0.8, 1.3, 4.0, 9.0};
  const auto wa = wavelet_transform(a, f, kDefault);
  const auto wb = wavelet_transform(b, f, kDefault);
  const auto ws = wavelet_transform(sum, f, kDefault);
  ASSERT_TRUE(wa.ok() && wb.ok() && ws.ok());
  for (std::size_t i = 0; i < ws->coefficients.size(); ++i)
    ASSERT_LT(std::abs(ws->coefficients[i] - (2.0 * wa->coefficients[i] - 3.0 * wb->coefficients[i])), 1e-12);
}

TEST(WaveletTransform, PowerMapIsTheSquaredModulusOnEveryStrideThSample) {
  const auto x =
      sampled(5.0, 0.01, 1003, [](double t) { return tone(1.0, 2.0, 0.0, t) + tone(0.5, 7.0, 1.0, t); });
  const std::vector<double> f{1.0, 2.0, 7.0};
  const auto w = wavelet_transform(x, f, kDefault);
  const auto p = wavelet_power(x, f, kDefault, {}, 7);
  ASSERT_TRUE(w.ok() && p.ok());
  EXPECT_EQ(p->n_times, 144u);  // samples 0, 7, ..., 1001
  EXPECT_DOUBLE_EQ(p->t0, 5.0);
  EXPECT_DOUBLE_EQ(p->dt, 0.07);
  for (std::size_t k = 0; k < f.size(); ++k)
    for (std::size_t j = 0; j < p->n_times; ++j) ASSERT_EQ(p->at(k, j), std::norm(w->at(k, 7 * j)));
}

TEST(WaveletTransform, OfAComplexExponentialIsPsihatTimesTheExponential) {
  // Real tones at f0: W(f) = (A / 2) e^(i (2 pi f0 b + phi)) psihat(C f0 / f), the phase of
  // conj(psi) correlation; at f = f0 the coefficient has the tone's own phase.
  const double f0 = 3.0, phase = 0.7;
  const auto x = sampled(0.0, 0.01, 4001, [&](double t) { return tone(2.0, f0, phase, t); });
  const std::vector<double> f{2.5, 3.0, 3.5};
  const auto w = wavelet_transform(x, f, kDefault);
  ASSERT_TRUE(w.ok());
  for (std::size_t k = 0; k < f.size(); ++k) {
    for (std::size_t n = 1500; n < 2500; n += 97) {
      const double b = 0.01 * double(n);
      const std::complex<double> expected =
          std::polar(1.0 * morlet_fourier(kDefault, kDefault.centre * f0 / f[k]), 2 * M_PI * f0 * b + phase);
      ASSERT_LT(std::abs(w->at(k, n) - expected), 1e-6) << f[k] << " Hz, t " << b;
    }
  }
}

}  // namespace
}  // namespace vivfarm::analysis
