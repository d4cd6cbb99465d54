// The ridge of a tone and of linear chirps: the frequency of maximum power follows the
// signal's frequency outside the cone of influence, and the tone's power is A^2 / 4 (the
// 1 / a normalisation, analysis/morlet_cwt.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "analysis/cone_of_influence.hpp"
#include "analysis/frequency_grid.hpp"
#include "analysis/morlet_cwt.hpp"
#include "analysis/ridge.hpp"
#include "tests/analysis/test_signals.hpp"

namespace vivfarm::analysis {
namespace {

using analysis_test::sampled;
const MorletWavelet kDefault{1.5, 1.0};
constexpr double kPi = std::numbers::pi;

// Samples at least `margin` e-folding times tau = sqrt(B) C / f from both ends: margin 1 is
// outside the cone of influence at f.
bool clear_of_edges(double t, double t_end, double f, double margin) {
  const double tau = efolding_time(MorletWavelet{1.5, 1.0}, f);
  return t >= margin * tau && t_end - t >= margin * tau;
}

// A tone between two voices: 0.5 to 8 Hz at 32 voices has neighbours 2^(1/32) apart, and
// 2 * 2^(1/64) Hz is 1.09 % from both, so a ridge on the grid alone would miss 1 %.
//
// Near the ends the record's edge takes more from the lower frequencies (their wavelets are
// longer, their cones wider) than from the higher, and pushes the ridge up: by 1.5 % at the
// cone's edge for cmor1.5-1.0 (measured here: 1.47 % at d = tau, 1.03 % at 1.19 tau, 0.89 %
// at 1.25 tau, 0.1 % at 2 tau; the shift goes as 1 / (B C^2), the curvature of ln power
// across scales). So: 2 % everywhere outside the cone, 1 % from 1.25 tau on, and the grid
// refinement's own error, 1e-4, from 3 tau on (where the edge's part, erfc(3) / 2, is 1e-5).
TEST(Ridge, OfAToneBetweenVoicesIsItsFrequencyOutsideTheCone) {
  const double f0 = 2.0 * std::exp2(1.0 / 64);
  const double amplitude = 0.8;
  const auto x =
      sampled(0.0, 0.01, 6001, [&](double t) { return analysis_test::tone(amplitude, f0, 0.4, t); });
  const auto f = log_frequency_grid(0.5, 8.0, 32);
  ASSERT_TRUE(f.ok());
  const auto map = wavelet_power(x, *f, kDefault);
  ASSERT_TRUE(map.ok()) << map.error().message;
  const Ridge ridge = ridge_of(*map);
  const ConeBounds outside = cone_bounds(kDefault, f0, x.dt, x.values.size());
  ASSERT_LT(outside.first, outside.last);
  double worst_outside = 0, worst_beyond_125 = 0, worst_interior = 0;
  for (std::size_t n = outside.first; n < outside.last; ++n) {
    const double t = x.t0 + x.dt * double(n);
    const double error = std::abs(ridge.frequency[n] / f0 - 1.0);
    worst_outside = std::max(worst_outside, error);
    if (clear_of_edges(t, x.t_end(), f0, 1.25)) worst_beyond_125 = std::max(worst_beyond_125, error);
    if (!clear_of_edges(t, x.t_end(), f0, 3.0)) continue;
    worst_interior = std::max(worst_interior, error);
    // The 1 / a normalisation: power A^2 / 4 at the tone. The grid's best voice is half a
    // voice off, |psihat|^2 = exp(-2 pi^2 B (2^(1/64) - 1)^2) = 0.9965 there.
    ASSERT_LE(ridge.power[n], amplitude * amplitude / 4 * 1.0001) << "t " << t;
    ASSERT_GE(ridge.power[n], amplitude * amplitude / 4 * 0.9960) << "t " << t;
  }
  std::printf("tone ridge: max relative error %.2e outside the cone, %.2e from 1.25 tau, %.2e from 3 tau\n",
              worst_outside, worst_beyond_125, worst_interior);
  EXPECT_LT(worst_outside, 0.02);
  EXPECT_LT(worst_beyond_125, 0.01);
  EXPECT_LT(worst_interior, 1e-4);
}

// A linear chirp cos(2 pi (f0 t + k t^2 / 2)), f(t) = f0 + k t. Under a Gaussian wavelet
// its power is, in closed form, (1 + (pi k B a^2)^2)^(-1/2) exp(-2 pi^2 B (f a - C)^2 /
// (1 + (pi k B a^2)^2)): the ridge sits above f(t) by about rho^2 / (8 pi^2 B C^2), with
// rho = 2 pi B C^2 k / f^2 the drift of the frequency across the wavelet (k times the
// e-folding time sqrt(B) C / f) over its resolution (the relative bandwidth
// 1 / (2 pi C sqrt(B)) times f).
double chirp_ridge_bias(const MorletWavelet& w, double k, double f) {
  // The maximum over the scale of the closed form, by golden-section search on ln power.
  auto log_power = [&](double a) {
    const double q = kPi * k * w.bandwidth * a * a;
    const double d = f * a - w.centre;
    return -0.5 * std::log1p(q * q) - 2 * kPi * kPi * w.bandwidth * d * d / (1 + q * q);
  };
  double lo = 0.7 * w.centre / f, hi = 1.3 * w.centre / f;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double a1 = hi - g * (hi - lo), a2 = lo + g * (hi - lo);
    (log_power(a1) < log_power(a2) ? lo : hi) = (log_power(a1) < log_power(a2) ? a1 : a2);
  }
  return w.centre / (0.5 * (lo + hi)) / f - 1.0;
}

struct ChirpRun {
  double worst_against_f = 0;     // max |ridge / f(t) - 1| from 1.5 tau(f(t)) on
  double worst_against_bias = 0;  // max |ridge / (f(t) (1 + bias)) - 1|
  double largest_bias = 0;
  double interior_against_bias = 0;  // the same from 3 tau on, where the edges' part is 1e-5
};

ChirpRun run_chirp(double f0, double k, double duration) {
  const double dt = 0.01;
  const auto n = static_cast<std::size_t>(std::lround(duration / dt)) + 1;
  const auto x =
      sampled(0.0, dt, n, [&](double t) { return std::cos(2 * kPi * (f0 * t + 0.5 * k * t * t)); });
  const auto f = log_frequency_grid(0.25, 16.0, 32);
  EXPECT_TRUE(f.ok());
  const auto map = wavelet_power(x, *f, kDefault);
  EXPECT_TRUE(map.ok()) << map.error().message;
  const Ridge ridge = ridge_of(*map);
  ChirpRun out;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = dt * double(i);
    const double fi = f0 + k * t;
    if (!clear_of_edges(t, x.t_end(), fi, 1.5)) continue;
    const double bias = chirp_ridge_bias(kDefault, k, fi);
    out.largest_bias = std::max(out.largest_bias, std::abs(bias));
    out.worst_against_f = std::max(out.worst_against_f, std::abs(ridge.frequency[i] / fi - 1));
    out.worst_against_bias =
        std::max(out.worst_against_bias, std::abs(ridge.frequency[i] / (fi * (1 + bias)) - 1));
    if (clear_of_edges(t, x.t_end(), fi, 3.0))
      out.interior_against_bias =
          std::max(out.interior_against_bias, std::abs(ridge.frequency[i] / (fi * (1 + bias)) - 1));
  }
  return out;
}

// 1.5 to 7.5 Hz in 60 s (k = 0.1 Hz/s): rho = 0.42 at 1.5 Hz, where the closed form puts the
// ridge 0.11 % above f(t). The record's start cuts off the chirp's lower frequencies, so the
// edge moves its ridge more than a tone's (1.6 % at 1.25 tau, against 0.9 %): from 1.5
// e-folding times off the ends the ridge is within 1 % of f(t) (0.93 % measured, near the
// start), a thirteenth of the wavelet's 13 % resolution.
TEST(Ridge, OfASlowLinearChirpFollowsItsFrequencyWithinOnePercent) {
  const ChirpRun run = run_chirp(1.5, 0.1, 60.0);
  std::printf(
      "slow chirp: ridge vs f(t) %.2e, vs the closed form's ridge %.2e (%.2e from 3 tau), largest bias "
      "%.2e\n",
      run.worst_against_f, run.worst_against_bias, run.interior_against_bias, run.largest_bias);
  EXPECT_LT(run.largest_bias, 2e-3);
  EXPECT_LT(run.worst_against_f, 0.01);
  // From 3 tau on, the edges' part is 1e-5: what is left is the ridge's parabola through
  // three voices on a curve that is not quite a parabola (7e-5 for a tone, ridge test
  // above; 2.4e-4 measured here), against 1e-3.
  EXPECT_LT(run.interior_against_bias, 1e-3);
}

// 0.6 to 3.6 Hz in 15 s (k = 0.2 Hz/s): 1.5 e-folding times from the start (t = 2 s,
// f = 1 Hz) rho = 1.9 and the closed form puts the ridge about 3 % above f(t); the
// transform's ridge leaves f(t) by that bias, and follows the closed form's ridge within
// 1 % (the edge's own part included).
TEST(Ridge, OfAFastLinearChirpLeavesItsFrequencyAsTheClosedFormSays) {
  const ChirpRun run = run_chirp(0.6, 0.2, 15.0);
  std::printf(
      "fast chirp: ridge vs f(t) %.2e, vs the closed form's ridge %.2e (%.2e from 3 tau), largest bias "
      "%.2e\n",
      run.worst_against_f, run.worst_against_bias, run.interior_against_bias, run.largest_bias);
  EXPECT_GT(run.largest_bias, 0.02);
  EXPECT_GT(run.worst_against_f, 0.015);
  EXPECT_LT(run.worst_against_bias, 0.01);
  EXPECT_LT(run.interior_against_bias, 1e-3);  // 2.3e-4 measured, as the slow chirp's
}

}  // namespace
}  // namespace vivfarm::analysis
