// Transverse natural frequencies of a taut line (docs/verification.md,
// "Natural frequencies"): a pinned-pinned line under pretension, with bending
// stiffness and added mass, against the string-with-bending theory.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

constexpr double kPi = std::numbers::pi;

// Times at which a sampled signal crosses zero (linear interpolation; at a
// zero of a sinusoid the signal is at an inflection, so the error is O(dt^3)).
std::vector<double> zero_crossings(const std::vector<double>& t, const std::vector<double>& s) {
  std::vector<double> out;
  for (size_t k = 1; k < s.size(); ++k)
    if ((s[k - 1] < 0) != (s[k] < 0))
      out.push_back(t[k - 1] + (t[k] - t[k - 1]) * s[k - 1] / (s[k - 1] - s[k]));
  return out;
}

// Frequency from the first and last zero crossing: half a period between
// consecutive crossings.
double crossing_frequency(const std::vector<double>& z) {
  return 0.5 * static_cast<double>(z.size() - 1) / (z.back() - z.front());
}

TEST(NaturalFrequencies, TautLineWithBendingMatchesStringBeamTheory) {
  // The line: the paper's cable section, BA 0, Cd 0, no VIV (10 columns), in
  // water (added mass Ca = 1), gravity off so that it stays straight.
  constexpr double D = 0.076, W = 4.73;       // m, kg/m
  constexpr double EA = 1.0e6;                // N
  constexpr double EI = 5000;                 // N m^2: bending adds 2.4, 9.4, 20 % to f1..f3
  constexpr double rho = 1025, Ca = 1.0;      // kg/m^3, -
  constexpr double span = 10.0;               // m between the pins
  constexpr double strain = 0.01;             // -, pretension T = EA strain = 10 kN
  constexpr double L0 = span / (1 + strain);  // m, unstretched length
  constexpr int N = 50;                       // segments (see the discretisation note below)
  DeckText d;
  d.line_types = {line_type("taut", D, W, EA, 0, EI, 0, Ca, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -10}, 0, 0, 0, 0),
              point_row(2, "Fixed", {span, 0, -10}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "taut", "1", "2", L0, N)};
  d.options = {"rk4 tScheme", "0.0002 dtM", "50 WtrDpth", num(rho) + " WtrDnsty",
               "0 g",         "0 Currents", "0 TmaxIC"};
  Rig rig(d.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();

  // Theory: pinned-pinned string with bending stiffness,
  // f_n = n/(2 span) sqrt(T/m_eff) sqrt(1 + (n pi)^2 EI / (T span^2)),
  // m_eff the mass per stretched length including added mass.
  const double T = EA * strain;
  const double m_eff = (W + rho * kPi / 4 * D * D * Ca) * L0 / span;  // kg/m
  std::vector<double> f_theory, f_discrete;
  for (int n = 1; n <= 3; ++n) {
    f_theory.push_back(n / (2 * span) * std::sqrt(T / m_eff) *
                       std::sqrt(1 + n * n * kPi * kPi * EI / (T * span * span)));
    // The same line lumped into N segments of length l: the sine shapes stay
    // exact modes and omega^2 = [4 T s^2 / l^2 + 16 EI s^4 / l^4] / m_eff with
    // s = sin(n pi / 2N). For N = 50 this is 0.02, 0.08, 0.19 % below the
    // continuum, so the 1 % bound tests the physics, not the lumping.
    const double l = span / N, s = std::sin(n * kPi / (2 * N));
    f_discrete.push_back(
        std::sqrt((4 * T * s * s / (l * l) + 16 * EI * std::pow(s, 4) / std::pow(l, 4)) / m_eff) / (2 * kPi));
  }

  // Excite modes 1-3 at once with small amplitudes (1 mm on 10 m: the tension
  // changes by ~1e-6 relative, so the motion is linear), released at rest.
  const std::vector<double> amp{1.0e-3, 0.6e-3, 0.4e-3};  // m
  StateVec x = rig.sys().initial_state();
  for (int i = 1; i < N; ++i)
    for (int n = 1; n <= 3; ++n) x[node_offset(m, 0, i) + 1] += amp[n - 1] * std::sin(n * kPi * i / N);

  // Modal coordinates by projection onto the discrete sine shapes (exactly
  // orthogonal on the N - 1 internal nodes), sampled every step.
  constexpr double dt = 2e-4, t_end = 2.5;  // s: 4 periods of f1, 40 of f3
  auto rk4 = stepper("rk4", dt);
  std::vector<double> ts;
  std::vector<std::vector<double>> q(3);
  double t = 0;
  const auto sample = [&] {
    ts.push_back(t);
    for (int n = 1; n <= 3; ++n) {
      double s = 0;
      for (int i = 1; i < N; ++i) s += x[node_offset(m, 0, i) + 1] * std::sin(n * kPi * i / N);
      q[static_cast<size_t>(n - 1)].push_back(2.0 / N * s);
    }
  };
  sample();
  while (t < t_end - 0.5 * dt) {
    rk4->step(rig.sys(), t, x);
    t += dt;
    sample();
  }
  for (int n = 1; n <= 3; ++n) {
    const auto z = zero_crossings(ts, q[static_cast<size_t>(n - 1)]);
    ASSERT_GE(z.size(), 6u) << "mode " << n;
    const double f = crossing_frequency(z);
    const double ft = f_theory[static_cast<size_t>(n - 1)], fd = f_discrete[static_cast<size_t>(n - 1)];
    std::printf("mode %d: model %.6f Hz, lumped theory %.6f Hz, continuum theory %.6f Hz (%+.3f %%)\n", n, f,
                fd, ft, 100 * (f / ft - 1));
    // The bound against the continuum theory.
    EXPECT_NEAR(f, ft, 0.01 * ft) << "mode " << n;
    // And the lumped model's own frequencies, which the solver must hit up to
    // the frequency estimate (crossings over a few periods at dt = 2e-4 s:
    // better than 1e-5) and RK4's phase error (omega dt)^4 / 120 < 1e-7.
    // Measured 2e-6; bound 1e-4.
    EXPECT_NEAR(f, fd, 1e-4 * fd) << "mode " << n;
  }
}

}  // namespace
}  // namespace vivfarm::verify
