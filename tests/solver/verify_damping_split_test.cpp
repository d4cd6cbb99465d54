// The damping split (`lsrk54-damp`, integrate/damping_split.cpp): the axial
// damping applied implicitly in a Strang splitting around lsrk54. It converges
// to the unsplit model at the splitting's order, 2, and on the example bare
// cable it stays stable and accurate at steps where lsrk54 itself diverges.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/integrate/auto_scheme.hpp"
#include "solver/integrate/damping_split.hpp"
#include "solver/run/simulate.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

// A taut cable (anchor at -20 m, fairlead at -1 m, 2.7 % pretension) in a steady
// uniform current with a cross-flow part, as in the convergence tests, with
// critical axial damping (BA = -1) so that the split has something to do.
// Soft axial stiffness (EA 1e5 N) keeps every mode slow.
std::string damped_deck() {
  DeckText d;
  d.line_types = {line_type("cable", 0.076, 4.73, 1.0e5, -1, 71e3, 1.2, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -20}, 0, 0, 0, 0), point_row(2, "Fixed", {0, 0, -1}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "cable", "1", "2", 18.5, 10)};
  d.options = {"rk4 tScheme", "0.001 dtM", "25 WtrDpth", "1025 WtrDnsty", "9.81 g", "1 Currents", "0 TmaxIC"};
  return d.str();
}

StateVec state_at_1s(const std::string& scheme, double h) {
  Rig rig(damped_deck(), current::CurrentField::steady({-25, 0}, {{1.0, 0.6, 0}, {1.0, 0.6, 0}}));
  EXPECT_TRUE(rig.ok()) << rig.error();
  if (!rig.ok()) return {};
  auto st = stepper(scheme, h);
  StateVec x = rig.sys().initial_state();
  const long n = std::lround(1.0 / h);
  for (long k = 0; k < n; ++k) st->step(rig.sys(), static_cast<double>(k) * h, x);
  return x.head(2 * rig.model().n_pos);  // positions and velocities
}

TEST(DampingSplit, ConvergesToTheUnsplitModelAtSecondOrder) {
  // Reference: RK4 on the unsplit model at 6.25e-5 s (error ~1e-14 m by its order 4).
  const StateVec ref = state_at_1s("rk4", 6.25e-5);
  ASSERT_GT(ref.size(), 0);
  // From 2e-3 s down (at 4e-3 s the observed order is 2.6: not yet asymptotic).
  const std::vector<double> h{2e-3, 1e-3, 5e-4, 2.5e-4};
  std::vector<double> err;
  for (double dt : h) err.push_back((state_at_1s("lsrk54-damp", dt) - ref).cwiseAbs().maxCoeff());
  for (size_t i = 0; i + 1 < err.size(); ++i) {
    const double p = std::log2(err[i] / err[i + 1]);
    std::printf("lsrk54-damp h %.2e: max state error %.3e, observed order %.2f\n", h[i], err[i], p);
    // Strang splitting with the trapezoidal rule for the damping: order 2.
    EXPECT_NEAR(p, 2, 0.3) << "at h " << h[i];
  }
  EXPECT_LT(err.back(), 1e-3 * ref.cwiseAbs().maxCoeff());  // and it converges to the same model
}

// Auto's step for lsrk54-damp rests on axial_mode_bound, 2 sqrt(EA / (l m_ax)):
// Gershgorin's bound on a uniform chain's axial modes between fixed ends, whose
// highest mode with N segments is 2 sqrt(k / m) sin((N - 1) pi / (2 N)). The
// deck above is taut at t = 0 (2.7 % strain), so the Jacobian shows that mode:
// with the damping off, rho(J) lies between the chain's mode and the bound.
TEST(DampingSplit, TheAxialBoundCoversATautLinesModes) {
  Rig rig(damped_deck(), current::CurrentField::steady({-25, 0}, {{1.0, 0.6, 0}, {1.0, 0.6, 0}}));
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto split = integrate::damping_split_lines(rig.model());
  ASSERT_EQ(split, std::vector<char>{1});
  physics::EvalOptions opt;
  opt.damping_off = &split;
  const double rho = integrate::estimate_spectral_radius(rig.sys(), 0.0, rig.sys().initial_state(), opt);
  const double bound = integrate::axial_mode_bound(rig.model());
  const double chain = bound * std::sin(9 * M_PI / 20);  // N = 10
  std::printf("rho(J) without damping %.2f 1/s, chain's top mode %.2f, bound %.2f\n", rho, chain, bound);
  EXPECT_LE(rho, bound);
  EXPECT_GE(rho, 0.99 * chain);  // the power iteration's estimate (geometric mean of its late iterates)
}

// The example bare cable under P1, 2 s: its step limit is the axial damping
// (rho(J) = 8617 1/s, so lsrk54 is unstable above 4.6567 / 8617 = 5.4e-4 s).
run::RunResult bare_cable(const std::string& scheme, std::optional<double> dt) {
  const std::string dir = std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1";
  auto d = deck::read_deck_file(dir + "/cable_baseline.dat");
  EXPECT_TRUE(d.ok());
  auto cur = current::read_deck_current(*d);
  EXPECT_TRUE(cur.ok());
  run::RunSettings s;
  s.t_end = 2.0;
  s.window_b = 2.0;
  s.scheme = scheme;
  s.dt = dt;
  auto r = run::simulate(*d, *cur, s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : run::RunResult{};
}

TEST(DampingSplit, StableAndAccurateWhereLsrk54Diverges) {
  const auto fine = bare_cable("rk4c", 5e-5);
  const auto plain = bare_cable("lsrk54", 8e-4);
  EXPECT_EQ(plain.status, run::RunStatus::Diverged);  // 8e-4 * 8617 = 6.9 > 4.6567
  const auto split = bare_cable("lsrk54-damp", 8e-4);
  ASSERT_EQ(split.status, run::RunStatus::Ok);
  // The bar for the bare cable is 1 %; measured over 10 s: at most 0.08 %.
  EXPECT_NEAR(split.E_VIV, fine.E_VIV, 0.01 * std::abs(fine.E_VIV));
  EXPECT_NEAR(split.E_drag, fine.E_drag, 0.01 * std::abs(fine.E_drag));
  for (size_t k = 0; k < fine.P2P.size(); ++k)
    EXPECT_NEAR(split.P2P[k], fine.P2P[k], 0.01 * fine.P2P[k]) << k;
  // And auto, which takes this scheme here at 0.9 of lsrk54's imaginary limit over
  // hypot(rho(J) of the rest at t = 0, 878 1/s; the bound, 4328 1/s) = 4416 1/s: 6.8e-4 s.
  const auto aut = bare_cable("auto", std::nullopt);
  ASSERT_EQ(aut.status, run::RunStatus::Ok);
  EXPECT_NEAR(aut.dt, integrate::kDampBoundFraction * integrate::kLsrk54ImagStabilityLimit / 4416.0, 1e-6);
  EXPECT_NEAR(aut.E_VIV, fine.E_VIV, 0.01 * std::abs(fine.E_VIV));
  EXPECT_NEAR(aut.E_drag, fine.E_drag, 0.01 * std::abs(fine.E_drag));
  for (size_t k = 0; k < fine.P2P.size(); ++k) EXPECT_NEAR(aut.P2P[k], fine.P2P[k], 0.01 * fine.P2P[k]) << k;
}

}  // namespace
}  // namespace vivfarm::verify
