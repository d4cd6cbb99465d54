// A BNES on a still rod (docs/verification.md, "BNES on a still rod"): the
// slider's force against paper Eq. 3 across the stroke, an undamped free
// oscillation that conserves energy, and a damped one against an independent
// integration of the SDOF law (Eqs. 2-3).
#include <gtest/gtest.h>

#include <cmath>
#include <ostream>

#include "tests/solver/verify_bnes_sdof.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

// The paper's geometry (docs/model-equations.md section 3): l0 = 0.5 m, 2L = 0.99807 m,
// phi0 = acos(L / l0) = 3.56 deg, y0 = 0.031049 m; a 4 kg mass.
constexpr double kL = 0.499035;  // m
constexpr double kL0 = 0.5;      // m
constexpr double kM = 4.0;       // kg
constexpr double kZc = -10.0;    // m, rod centre

// How the rod is held still. The deck reader takes sliders on Free rods only,
// so the Fixed case is the same deck with the rod's attachment set in code
// (the model and the system support a slider on a fixed rod: the mass is then
// a one-degree-of-freedom oscillator). The heavy free rod (1e12 kg/m, no
// gravity, no hydrodynamics) goes through the coupled rod-slider solve used in
// practice; it recoils by M / M_rod = 4e-12 of the mass's motion.
enum class Hold { Fixed, HeavyFree };

void PrintTo(Hold h, std::ostream* os) { *os << (h == Hold::Fixed ? "fixed rod" : "heavy free rod"); }

std::string hold_name(const ::testing::TestParamInfo<Hold>& info) {
  return info.param == Hold::Fixed ? "FixedRod" : "HeavyFreeRod";
}

// A rod along z, the mass on a slider along +y, two chords. No hydrodynamics
// on anything that moves: the point has no volume, CdA or Ca, the chords are
// massless with Cd = Ca = 0, the rod has Cd = Ca = 0. Gravity (fixed rod only)
// is along z, normal to the slider, so the mass feels only the chords.
struct StillRodBnes {
  BnesSdof law;
  Rig rig;
  int s_off = 0;  // slider offset's index in the state
  int v_off = 0;  // slider rate's index in the state

  StillRodBnes(Hold hold, double EA, double BA, double y_start)
      : law{kL, kL0, EA, BA, kM}, rig(make_deck(hold, EA, BA, y_start)) {
    if (!rig.ok()) return;
    s_off = rig.model().sliders.at(0).state_offset;
    v_off = rig.model().n_pos + s_off;
  }

  static deck::Deck make_deck(Hold hold, double EA, double BA, double y_start) {
    DeckText d;
    d.line_types = {line_type("chord", 0.0001, 0, EA, BA, 0, 0, 0, 0, 0)};
    d.rod_types = {hold == Hold::Fixed ? "bnesrod 0.076 4.73 0 0 0 0" : "bnesrod 0.076 1e12 0 0 0 0"};
    d.rods = {rod_row(1, "bnesrod", "Free", {0, 0, kZc + kL}, {0, 0, kZc - kL}, 2)};
    d.points = {point_row(1, "Free", {0, y_start, kZc}, kM, 0, 0, 0)};
    d.lines = {line_row(1, "chord", "R1A", "1", kL0, 1), line_row(2, "chord", "R1B", "1", kL0, 1)};
    d.sliders = {"1 1 1 y"};
    d.options = {
        "rk4 tScheme", "0.0001 dtM", "50 WtrDpth", "1025 WtrDnsty", hold == Hold::Fixed ? "9.81 g" : "0 g",
        "0 Currents",  "0 TmaxIC"};
    auto read = deck::read_deck_text(d.str(), "verify.dat");
    EXPECT_TRUE(read.ok()) << (read.ok() ? "" : read.error().message);
    if (!read.ok()) return {};
    if (hold == Hold::Fixed) read->rods.at(0).attachment = deck::Attachment::Fixed;
    return std::move(*read);
  }

  // Force on the mass along the slider (N) at offset y and rate ydot.
  double force(double y, double ydot) {
    StateVec x = rig.sys().initial_state();
    x[s_off] = y;
    x[v_off] = ydot;
    StateVec dx;
    rig.sys().derivative(0.0, x, dx, {});
    return kM * dx[v_off];
  }
};

class BnesStillRod : public ::testing::TestWithParam<Hold> {};

TEST_P(BnesStillRod, SliderForceFollowsEq3AcrossTheStroke) {
  constexpr double EA = 1.0e6, BA = 300;  // N, N s: the paper's lightest chord
  StillRodBnes b(GetParam(), EA, BA, 0.031049457);
  ASSERT_TRUE(b.rig.ok()) << b.rig.error();
  const double y0 = b.law.y0();
  ASSERT_NEAR(y0, 0.031049, 1e-6);  // docs/model-equations.md section 3
  EXPECT_NEAR(b.rig.model().sliders[0].s0, 0.031049457, 1e-12);
  int outside = 0, inside = 0;
  for (double y = -0.08; y <= 0.0801; y += 0.0025) {
    // At rest: the spring force alone, restoring, zero in the dead band.
    const double expected = -b.law.spring(y);
    const double got = b.force(y, 0.0);
    EXPECT_NEAR(got, expected, 1e-9 * std::abs(expected) + 1e-9) << "y " << y;
    (std::abs(y) > y0 ? outside : inside) += 1;
    if (std::abs(y) < y0) {
      EXPECT_EQ(std::abs(got) < 1e-9, true) << "the dead band carries no spring force, y " << y;
    }
    // Moving: plus the projected chord damping, which acts slack or taut.
    for (double ydot : {-0.7, 1.3}) {
      const double exp_d = -(b.law.spring(y) + b.law.damping(y, ydot));
      EXPECT_NEAR(b.force(y, ydot), exp_d, 1e-9 * std::abs(exp_d) + 1e-9) << "y " << y << " ydot " << ydot;
    }
  }
  EXPECT_GT(outside, 20);  // both sides of the dead band, and inside it
  EXPECT_GT(inside, 20);
  // 5 mm outside the band the taut chords pull back with Eq. 3's 96.7 N.
  EXPECT_LT(b.force(y0 + 0.005, 0), -90.0);
  EXPECT_GT(b.force(-y0 - 0.005, 0), 90.0);
}

TEST_P(BnesStillRod, UndampedFreeOscillationConservesEnergy) {
  constexpr double EA = 1.0e6;       // N
  constexpr double y_start = 0.045;  // m: chords 0.21 % stretched, 2.25 J stored
  constexpr double t_end = 2.0;      // s: ~10 round trips through the dead band
  StillRodBnes b(GetParam(), EA, 0.0, y_start);
  ASSERT_TRUE(b.rig.ok()) << b.rig.error();
  const double E0 = b.law.energy(y_start, 0);
  double worst_at[2] = {0, 0};
  const double steps[2] = {1e-4, 5e-5};  // s: the reference decks' dtM, and half
  for (int run = 0; run < 2; ++run) {
    const double dt = steps[run];
    auto rk4 = stepper("rk4", dt);
    StateVec x = b.rig.sys().initial_state();
    ASSERT_NEAR(x[b.s_off], y_start, 1e-15);
    double y = y_start, v = 0;  // Eq. 2 stepped by the same RK4 outside the solver
    double worst = 0, worst_path = 0, y_min = 0, y_max = 0;
    int crossings = 0;
    for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
      const double before = x[b.s_off];
      rk4->step(b.rig.sys(), (k - 1) * dt, x);
      rk4_step(b.law, y, v, dt, y, v);
      if ((before < 0) != (x[b.s_off] < 0)) ++crossings;
      worst = std::max(worst, std::abs(b.law.energy(x[b.s_off], x[b.v_off]) / E0 - 1));
      worst_path = std::max(worst_path, std::abs(x[b.s_off] - y));
      y_min = std::min(y_min, x[b.s_off]);
      y_max = std::max(y_max, x[b.s_off]);
    }
    worst_at[run] = worst;
    std::printf(
        "dt %.0e: E0 %.6f J, worst relative energy error %.3e, %d centre crossings, "
        "max |s - s_RK4(Eq. 2)| %.2e m\n",
        dt, E0, worst, crossings, worst_path);
    // The slider is Eq. 2 under RK4: the same trajectory as the scalar law
    // stepped alone, to rounding (the heavy free rod adds its 4e-12 recoil).
    EXPECT_LT(worst_path, 1e-10);
    // It swings through the dead band to the far side and back, symmetric.
    EXPECT_GE(crossings, 16);
    EXPECT_NEAR(y_min, -y_start, 1e-5);
    EXPECT_NEAR(y_max, y_start, 1e-5);
  }
  // Conservation up to the integrator's error, which the dead band's edges
  // dominate: there the stiffness jumps from 0 to 2k (1 - l0/len) + ..., and
  // an RK4 step across the jump has an O(dt^3) local error instead of O(dt^5).
  // The scalar law under RK4 alone loses 4.3e-6 at dt = 1e-4 and 7.6e-7 at
  // 5e-5 (and 3e-12 when the steps land on the edges). Bounds: 1e-5 at the
  // reference step, and at least 4x less when the step halves (the order the
  // edge crossings allow), so that the energy converges to its initial value.
  EXPECT_LT(worst_at[0], 1e-5);
  EXPECT_LT(worst_at[1], worst_at[0] / 4);
}

TEST_P(BnesStillRod, DampedOscillationMatchesAnIndependentSdofIntegration) {
  constexpr double EA = 1.0e6, BA = 300;  // N, N s: BA = max(EA / 1e6, 300), the paper's rule
  constexpr double y_start = 0.06;        // m
  StillRodBnes b(GetParam(), EA, BA, y_start);
  ASSERT_TRUE(b.rig.ok()) << b.rig.error();
  constexpr double dt = 1e-4, t_end = 2.0;  // s
  auto rk4 = stepper("rk4", dt);
  StateVec x = b.rig.sys().initial_state();
  // The reference: Eqs. 2-3 integrated by RK4 at a step 100 times finer,
  // landing on every dead-band edge crossing.
  BnesReference ref(b.law, y_start, 0.0);
  double worst = 0, y_peak = 0;
  const double E0 = b.law.energy(y_start, 0);
  for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
    rk4->step(b.rig.sys(), (k - 1) * dt, x);
    ref.advance_to(k * dt, dt / 100);
    worst = std::max(worst, std::abs(x[b.s_off] - ref.y()));
    y_peak = std::max(y_peak, std::abs(ref.y()));
  }
  const double E_end = b.law.energy(ref.y(), ref.ydot());
  std::printf("damped: max |s - s_ref| = %.3e m over 2 s (peak %.4f m); energy %.4f -> %.4f J\n", worst,
              y_peak, E0, E_end);
  // The damping matters over the run (it is not a conservative test in disguise).
  EXPECT_LT(E_end, 0.7 * E0);
  // The solver at dt = 1e-4 against the fine reference: RK4's error at the
  // dead-band edges (see the undamped case), measured 2.1e-6 m = 3.5e-5 of the
  // stroke; the bound is 1e-4 of the stroke.
  EXPECT_LT(worst, 1e-4 * y_peak);
}

// Stiff chords (EA 1e10 N) at the cable's step. The hardening contact rings at
// ~1e4 rad/s, so at dt = 4.25e-4 s (the cable's stable step with sliders,
// bench) lsrk54 takes |h omega| of several per step and misses the bounce; the
// split scheme sub-steps the chords' flow (physics/slider_chords.hpp) and
// follows Eqs. 2-3. Undamped, so that the mass keeps bouncing from wall to
// wall (the paper's BA 1e4 N s stops it within two crossings of the band).
TEST_P(BnesStillRod, StiffChordsAtTheCablesStepFollowEq2WithTheSplitScheme) {
  constexpr double EA = 1.0e10, BA = 0.0;         // N, N s
  constexpr double y_start = 0.0, v_start = 0.5;  // m, m/s: through the dead band at a VIV-like speed
  constexpr double dt = 4.25e-4, t_end = 2.0;     // s
  StillRodBnes b(GetParam(), EA, BA, 0.01);
  ASSERT_TRUE(b.rig.ok()) << b.rig.error();
  double worst[2] = {0, 0}, y_peak = 0;
  int bounces = 0;
  const char* schemes[2] = {"lsrk54-split", "lsrk54"};
  for (int run = 0; run < 2; ++run) {
    auto st = stepper(schemes[run], dt);
    StateVec x = b.rig.sys().initial_state();
    x[b.s_off] = y_start;
    x[b.v_off] = v_start;
    BnesReference ref(b.law, y_start, v_start);
    double prev_v = v_start;
    for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
      st->step(b.rig.sys(), (k - 1) * dt, x);
      ref.advance_to(k * dt, 1e-6);
      if (!std::isfinite(x[b.s_off])) {
        worst[run] = INFINITY;
        break;
      }
      worst[run] = std::max(worst[run], std::abs(x[b.s_off] - ref.y()));
      if (run == 0) {
        y_peak = std::max(y_peak, std::abs(ref.y()));
        if ((prev_v > 0) != (ref.ydot() > 0)) ++bounces;
        prev_v = ref.ydot();
      }
    }
    std::printf("%s at dt %.3g s: max |s - s_ref| = %.3e m over %.1f s (peak %.4f m, %d bounces)\n",
                schemes[run], dt, worst[run], t_end, y_peak, bounces);
  }
  // The reference crosses the band (0.062 m at 0.5 m/s) and bounces off both walls.
  EXPECT_GE(bounces, 12);
  // The split scheme against the fine SDOF reference: RK4 sub-steps of
  // |h omega| <= 0.25, cut to end on each dead-band edge. Measured 8.5e-5 m
  // (2.7e-3 of the stroke) on both holds; bound 5e-3 of the stroke. (Without
  // the cut at the edges it was 2.4e-3 m.)
  EXPECT_LT(worst[0], 5e-3 * y_peak);
  // lsrk54 alone at the same step is far off (or unstable): the reason for the split.
  EXPECT_GT(worst[1], 100 * worst[0]);
}

INSTANTIATE_TEST_SUITE_P(Holds, BnesStillRod, ::testing::Values(Hold::Fixed, Hold::HeavyFree), hold_name);

}  // namespace
}  // namespace vivfarm::verify
