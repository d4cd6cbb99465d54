// Momentum exchange between a slider mass and its free rod (docs/verification.md,
// "Momentum"): no gravity, no water, nothing outside the rod, the mass and its
// two chords, so their total linear momentum is constant; so is the angular
// momentum about the slider's reference direction d, the one rotation that
// leaves the constraint n = normalize(d - (d.e) e) unchanged; and the energy.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "tests/solver/verify_free_bnes.hpp"

namespace vivfarm::verify {
namespace {

TEST(SliderMomentum, FreeRodAndMassExchangeMomentumAndConserveIt) {
  Rig rig(free_bnes(true).str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const int nv = m.n_pos;
  double dE_at[2] = {0, 0};
  const double steps[2] = {1e-4, 5e-5};  // s: the reference decks' dtM, and half
  for (int run = 0; run < 2; ++run) {
    StateVec x = rig.sys().initial_state();
    // The rod drifts and tumbles (its angular velocity normal to its axis, as
    // every load it can carry), the mass slides.
    x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0.2, -0.1, 0.3);
    x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.8, 0.3, 0.0);
    x[nv + m.sliders[0].state_offset] = 0.5;

    const double dt = steps[run], t_end = 1.0;  // s: the rod turns ~0.85 rad
    const Drifts d = drifts(rig, "rk4", dt, t_end, x);
    const Mechanics& m0 = d.start;
    const double P_scale = m0.P.norm();
    const double dP = d.P, dH = d.H.y(), dE = d.energy, rod_swing = d.rod_swing;
    const Vec3& H_drift = d.H;
    dE_at[run] = dE / m0.energy;
    std::printf(
        "dt %.0e: |P0| %.4f kg m/s, the rod's share swings by %.4f, the total drifts by %.2e; "
        "H_y drifts %.2e of |H| %.4f kg m^2/s; energy drifts %.2e of %.4f J\n",
        dt, P_scale, rod_swing, dP, dH, m0.H.norm(), dE, m0.energy);
    std::printf("        angular momentum drift about x, y, z: %.3e %.3e %.3e kg m^2/s\n", H_drift.x(),
                H_drift.y(), H_drift.z());
    // The exchange is real: the chords move more momentum than the total.
    EXPECT_GT(rod_swing, 0.5 * P_scale);
    // P and H_y are conserved by the equations; RK4 keeps them to O(dt^4)
    // because they are not linear in the state (n turns with e). Measured
    // 4e-13 and 1.4e-12; bounds 1e-9 of their scales. (H_x and H_z are not
    // invariants of this constraint: they move by ~1e-4 of |H| at any dt.)
    EXPECT_LT(dP, 1e-9 * P_scale);
    EXPECT_LT(dH, 1e-9 * m0.H.norm());
  }
  // Energy: conserved up to the integrator's error at the dead band's edges
  // (see verify_bnes_test): measured 1.6e-5 at dt = 1e-4 and 1.3e-6 at 5e-5.
  // Bounds: 5e-5, and at least 4x less when the step halves, so that it
  // converges to its initial value.
  EXPECT_LT(dE_at[0], 5e-5);
  EXPECT_LT(dE_at[1], dE_at[0] / 4);
}

// The split scheme (lsrk54-split) with stiff chords, EA 1e10 N, at the cable's
// step: the chords' flow moves momentum between mass and rod in sub-steps, the
// rest of the rod's and the mass's motion moves in lsrk54's step. The total
// is still conserved, and so is H_y; the energy converges as the step shrinks.
TEST(SliderMomentum, SplitSchemeConservesMomentumWithStiffChordsAtTheCablesStep) {
  constexpr double EA = 1.0e10;  // N
  Rig rig(free_bnes(true, EA).str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const int nv = m.n_pos;
  double dE_at[2] = {0, 0};
  const double steps[2] = {4.25e-4, 2.125e-4};  // s: the cable's stable step with sliders (bench), and half
  for (int run = 0; run < 2; ++run) {
    StateVec x = rig.sys().initial_state();
    x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0.2, -0.1, 0.3);
    x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.8, 0.3, 0.0);
    x[m.sliders[0].state_offset] = 0.0;         // m: in the dead band, chords slack
    x[nv + m.sliders[0].state_offset] = 0.5;    // m/s: it reaches the walls and bounces
    const double dt = steps[run], t_end = 1.0;  // s
    const Drifts d = drifts(rig, "lsrk54-split", dt, t_end, x, EA);
    const Mechanics& m0 = d.start;
    const double dP = d.P, dH = d.H.y(), dE = d.energy, rod_swing = d.rod_swing;
    dE_at[run] = dE / m0.energy;
    std::printf(
        "split, EA 1e10, dt %.3g: |P0| %.4f, rod share swings by %.4f, P drift %.2e; H_y drift %.2e of "
        "%.4f; energy drift %.2e of %.4f J\n",
        dt, m0.P.norm(), rod_swing, dP, dH, m0.H.norm(), dE, m0.energy);
    EXPECT_GT(rod_swing, 0.5 * m0.P.norm());
    // Each flow alone conserves P (the chords' force on the rod is minus that
    // on the mass, and the Coriolis term that comes with moving s is in the
    // chords' flow): measured 4e-14 and 1.1e-13; bound 1e-9 as for RK4 above.
    EXPECT_LT(dP, 1e-9 * m0.P.norm());
    // H_y is an invariant of the whole system but of neither flow alone, so the
    // splitting keeps it to its own error: measured 1.3e-6 and 2.9e-6 of 20.8
    // (6e-8 and 1.4e-7 relative). Bound 1e-6 relative.
    EXPECT_LT(dH, 1e-6 * m0.H.norm());
  }
  // Energy: the chords' sub-steps (RK4 at |h omega| <= 0.25) set it, not the
  // cable's step: measured 5.0e-5 and 4.8e-5 (7.4e-7 with sub-steps 2.5 times
  // shorter). Bound 1e-4 at both steps.
  EXPECT_LT(dE_at[0], 1e-4);
  EXPECT_LT(dE_at[1], 1e-4);
}

// The same without the SLIDERS section: MoorDyn's model, the mass a free
// point on two chords. Every force inside is central, so all three components
// of the angular momentum are conserved, which checks the rigid rod's own
// dynamics (inertia, the centripetal terms of its lumped nodes).
TEST(SliderMomentum, FreePointOnChordsConservesEveryMomentum) {
  Rig rig(free_bnes(false).str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const int nv = m.n_pos;
  double dE_at[2] = {0, 0};
  const double steps[2] = {5e-5, 2.5e-5};  // s
  for (int run = 0; run < 2; ++run) {
    StateVec x = rig.sys().initial_state();
    x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0.2, -0.1, 0.3);
    x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.8, 0.3, 0.0);
    x.segment<3>(nv + m.points[0].state_offset) = Vec3(0.1, 0.5, -0.2);
    const double dt = steps[run], t_end = 1.0;  // s
    const Drifts d = drifts(rig, "rk4", dt, t_end, x);
    const Mechanics& m0 = d.start;
    const double dP = d.P, dH = d.H_norm, dE = d.energy, rod_swing = d.rod_swing;
    dE_at[run] = dE / m0.energy;
    std::printf(
        "no slider, dt %.1e: |P0| %.4f, rod share swings by %.4f, P drift %.2e; |H| drift %.2e of %.4f; "
        "energy drift %.2e of %.4f J\n",
        dt, m0.P.norm(), rod_swing, dP, dH, m0.H.norm(), dE, m0.energy);
    EXPECT_GT(rod_swing, 0.5 * m0.P.norm());
    // Measured 3e-14 and 1e-10 relative; bounds 1e-9.
    EXPECT_LT(dP, 1e-9 * m0.P.norm());
    EXPECT_LT(dH, 1e-9 * m0.H.norm());
  }
  // Each chord now goes slack and taut on its own, and every passage through
  // its natural length costs RK4 an O(dt^3) local error: measured 8.7e-5 at
  // dt = 5e-5 and 2.1e-5 at 2.5e-5 (second order). Bounds: 5e-5 at the finer
  // step and at least 3x less per halving.
  EXPECT_LT(dE_at[1], 5e-5);
  EXPECT_LT(dE_at[1], dE_at[0] / 3);
}

// The split scheme without a slider: the mass on its two chords is carried by
// its rod in the cable flow and moves against it in the chords' flow
// (physics/carried_points.hpp), at the cable's step with EA 1e10 N.
TEST(SliderMomentum, SplitSchemeCarriesAFreePointOnStiffChordsAndConservesEveryMomentum) {
  constexpr double EA = 1.0e10;  // N
  Rig rig(free_bnes(false, EA).str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const int nv = m.n_pos;
  double dE_at[2] = {0, 0}, dH_at[2] = {0, 0};
  // s: the cable's step as for the slider above, and a step small against the
  // time between bounces (~4 ms).
  const double steps[2] = {4.25e-4, 2.5e-5};
  for (int run = 0; run < 2; ++run) {
    StateVec x = rig.sys().initial_state();
    x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0.2, -0.1, 0.3);
    x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.8, 0.3, 0.0);
    x.segment<3>(m.points[0].state_offset) = Vec3(0, 0.02, kZc);  // m: inside both chords' reach, slack
    x.segment<3>(nv + m.points[0].state_offset) = Vec3(0.1, 0.5, -0.2);  // m/s: it bounces off them
    const double dt = steps[run], t_end = 1.0;                           // s
    const Drifts d = drifts(rig, "lsrk54-split", dt, t_end, x, EA);
    const Mechanics& m0 = d.start;
    const double dP = d.P, dH = d.H_norm, dE = d.energy, rod_swing = d.rod_swing;
    dE_at[run] = dE / m0.energy;
    std::printf(
        "split, no slider, EA 1e10, dt %.3g: |P0| %.4f, rod share swings by %.4f, P drift %.2e; |H| drift "
        "%.2e of %.4f; energy drift %.2e of %.4f J\n",
        dt, m0.P.norm(), rod_swing, dP, dH, m0.H.norm(), dE, m0.energy);
    dH_at[run] = dH / m0.H.norm();
    EXPECT_GT(rod_swing, 0.5 * m0.P.norm());
    // The chords' forces and the carrying force q are internal to rod + mass in
    // both flows: measured 3e-13 and 1e-13 of |P|; bound 1e-9 as above.
    EXPECT_LT(dP, 1e-9 * m0.P.norm());
  }
  // H: each flow changes it (the cable flow moves the mass with its rod, the
  // chords' flow against it), their sum does not, so the splitting keeps it to
  // its own error, which converges: measured 1.1e-4 at 4.25e-4 s and 1.4e-6 at
  // 2.5e-5 s (relative). Bounds 3e-4 at the cable's step, and at least 16 times
  // less at the 17 times smaller step (second order would give 289).
  EXPECT_LT(dH_at[0], 3e-4);
  EXPECT_LT(dH_at[1], dH_at[0] / 16);
  // Energy: the chords' sub-steps set it (RK4 at |h omega| <= 0.25 through
  // ~250 elastic bounces in 1 s), not the cable's step: measured 5.4e-3 and
  // 4.5e-3. Bound 1e-2 at both steps.
  EXPECT_LT(dE_at[0], 1e-2);
  EXPECT_LT(dE_at[1], 1e-2);
}

// The two flows of the split add up to the full equations: at one state with
// the chords slack and at one with a chord stretched, the cable flow's
// derivative (the mass carried) plus the chords' flow's (from a sub-step of
// 1e-9 s) equals the unsplit derivative.
TEST(SliderMomentum, CarriedPointFlowsAddUpToTheFullEquations) {
  constexpr double EA = 1.0e10;  // N
  Rig rig(free_bnes(false, EA, 1e4).str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const int nv = m.n_pos;
  // m above the centre: 0.3 mm (both chords slack) and 0.47 mm (one stretched by 5 um,
  // as by a mass hitting it at 0.5 m/s: v / omega).
  for (const double dz : {3e-4, 4.7e-4}) {
    StateVec x = rig.sys().initial_state();
    x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0.2, -0.1, 0.3);
    x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.8, 0.3, 0.0);
    x.segment<3>(m.points[0].state_offset) = Vec3(0.01, 0.02, kZc + dz);
    x.segment<3>(nv + m.points[0].state_offset) = Vec3(0.1, 0.5, -0.2);
    physics::EvalOptions full, cable;
    cable.split_chords = true;
    StateVec f, fa;
    rig.sys().derivative(0, x, f, full);
    rig.sys().derivative(0, x, fa, cable);
    // The chords' flow's derivative from its motion over tau and 2 tau,
    // Richardson-extrapolated: truncation ~ (omega tau)^2 ~ 1e-7 at omega ~ 1e5
    // rad/s, rounding ~ 1e-16 |x| / tau ~ 3e-7 m/s on positions near 10 m.
    constexpr double tau = 3e-9;  // s
    StateVec x1 = x, x2 = x;
    rig.sys().advance_chord_flows(x1, tau);
    rig.sys().advance_chord_flows(x2, 2 * tau);
    const StateVec fb = (4 * (x1 - x) - (x2 - x)) / (2 * tau);
    // Per block (positions, velocities): the mismatch against the block's scale.
    double worst = 0;
    for (const auto& [off, len] : {std::pair{0, nv}, std::pair{nv, nv}}) {
      const double scale =
          fa.segment(off, len).cwiseAbs().maxCoeff() + fb.segment(off, len).cwiseAbs().maxCoeff();
      worst = std::max(worst, (fa + fb - f).segment(off, len).cwiseAbs().maxCoeff() / scale);
    }
    std::printf("mass %.1e m above the centre: |f_cable + f_chords - f| up to %.2e of the block's scale\n",
                dz, worst);
    // Measured 9e-9 and 2e-8. Bound 1e-6; a split with q left out of either
    // flow is off by O(1) in the velocities.
    EXPECT_LT(worst, 1e-6);
  }
}

}  // namespace
}  // namespace vivfarm::verify
