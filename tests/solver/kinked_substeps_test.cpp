// kinked_substeps (physics/kinked_substeps.hpp): RK4 sub-steps through a force
// law with a kink, on a mass that flies freely onto a linear spring and off it.
// With x < 0 there is no force; with x > 0 the force is -k x. Starting at
// x = -a with speed v, the mass meets the spring at t1 = a / v, stays on it for
// half a period pi / omega, and leaves at x = 0 with speed -v.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

#include "solver/physics/kinked_substeps.hpp"

namespace vivfarm::physics {
namespace {

using Y = Eigen::Vector2d;  // x (m), v (m/s)

TEST(KinkedSubsteps, CutsEachSubstepAtTheKinkAndFollowsTheExactMotion) {
  const double omega = 2.0e4, a = 1e-3, v = 1.0;  // 1/s, m, m/s
  const double t1 = a / v, t_contact = M_PI / omega, t_after = 2e-4;
  const double tau = t1 + t_contact + t_after;
  int rk4_calls = 0;
  const auto rate = [&](const Y& y) { return Y(y[1], y[0] > 0 ? -omega * omega * y[0] : 0.0); };
  const auto rk4 = [&](const Y& y, double h, Y& out) {
    ++rk4_calls;
    const Y k1 = rate(y), k2 = rate(y + 0.5 * h * k1), k3 = rate(y + 0.5 * h * k2), k4 = rate(y + h * k3);
    out = y + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  };
  const auto stretches = [](const Y& y, std::vector<double>& out) { out.assign(1, y[0] / 1.0); };
  // Free flight in one sub-step; on the spring at |h omega| = kChordSubstepRate.
  const auto next_h = [&](const Y& y, double left, double) {
    return y[0] > 0 || (y[0] == 0 && y[1] > 0) ? kChordSubstepRate / omega : left;
  };
  Y y(-a, v), y1, ymid;
  std::vector<double> g0, g1;
  const int substeps = kinked_substeps(y, y1, ymid, tau, tau, rk4, stretches, next_h, g0, g1);
  // The exact end: off the spring at t1 + t_contact with speed -v, then free.
  const Y exact(-v * t_after, -v);
  std::printf("%d sub-steps, %d RK4 steps in all; end x %.9e (exact %.9e), v %.9f\n", substeps, rk4_calls,
              y[0], exact[0], y[1]);
  // RK4's error over the contact at h omega = 0.25: (h omega)^4 / 120 per sub-step in
  // phase (3e-5), times the ~13 sub-steps of pi / omega: 4e-4 of v.
  EXPECT_NEAR(y[1], exact[1], 4e-4 * v);
  EXPECT_NEAR(y[0], exact[0], 4e-4 * v * t_contact + 1e-12);
  // Two cuts (onto the spring, off it), each found in a few regula falsi steps.
  const int contact_substeps = static_cast<int>(std::ceil(t_contact * omega / kChordSubstepRate));
  EXPECT_LE(substeps, contact_substeps + 4);
  EXPECT_LE(rk4_calls, 2 * substeps + 2 * 12);
}

TEST(KinkedSubsteps, AStepNeedingMoreThanTheCapGivesUpWithANonFiniteState) {
  // A step that would take a million sub-steps (a 1e-9 m chord on a few kg looped for
  // minutes) stops at kMaxChordSubsteps and leaves the state NaN, which the run reports.
  Eigen::Vector2d y(1.0, 0.0), y1, ymid;
  std::vector<double> g0, g1;
  const auto drift = [](const Eigen::Vector2d& at, double h, Eigen::Vector2d& out) {
    out = at + Eigen::Vector2d(h, 0);
  };
  const auto no_chords = [](const Eigen::Vector2d&, std::vector<double>& out) { out.clear(); };
  const auto same_h = [](const Eigen::Vector2d&, double, double h) { return h; };
  const int taken = kinked_substeps(y, y1, ymid, 1.0, 1e-6, drift, no_chords, same_h, g0, g1);
  EXPECT_EQ(taken, -1);  // gave up, seen from the sub-step length before any sub-step
  EXPECT_TRUE(std::isnan(y[0]) && std::isnan(y[1]));
  // The count for a rate bound times a span: at least 1; past the cap (or NaN) one more than
  // it, and a step given that sub-step length gives up at once, not after the cap's sub-steps
  // of a length that would be wrong.
  EXPECT_EQ(chord_substeps_for(0.0), 1);
  EXPECT_EQ(chord_substeps_for(1.0), 4);  // 1 / kChordSubstepRate
  EXPECT_EQ(chord_substeps_for(kMaxChordSubsteps * kChordSubstepRate), kMaxChordSubsteps);
  EXPECT_EQ(chord_substeps_for(1e300), kMaxChordSubsteps + 1);
  EXPECT_EQ(chord_substeps_for(std::nan("")), kMaxChordSubsteps + 1);
  Eigen::Vector2d z(1.0, 0.0);
  const int given_up =
      kinked_substeps(z, y1, ymid, 1.0, 1.0 / chord_substeps_for(1e300), drift, no_chords, same_h, g0, g1);
  EXPECT_EQ(given_up, -1);
  EXPECT_TRUE(std::isnan(z[0]));
  // At the cap itself the step is taken whole.
  Eigen::Vector2d w(1.0, 0.0);
  EXPECT_EQ(kinked_substeps(w, y1, ymid, 1.0, 1.0 / kMaxChordSubsteps, drift, no_chords, same_h, g0, g1),
            kMaxChordSubsteps);
  EXPECT_NEAR(w[0], 2.0, 1e-9);
}

}  // namespace
}  // namespace vivfarm::physics
