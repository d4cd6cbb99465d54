// The auto scheme's step (integrate/auto_scheme.hpp, docs/solver-model.md):
// stable where the Jacobian at t = 0 cannot see the fastest modes.
#include <gtest/gtest.h>

#include <cmath>

#include "current/current_reader.hpp"
#include "deck/deck_override.hpp"
#include "deck/deck_reader.hpp"
#include "integrate/auto_scheme.hpp"
#include "run/simulate.hpp"
#include "verify_free_bnes.hpp"

namespace vivfarm::verify {
namespace {

// The BNES free in space without a slider, the mass at the dead band's edge
// (both chords exactly at natural length) and moving outwards: at t = 0 the
// tension-only chords are invisible to the Jacobian; a moment later they are
// taut. EA 1e8 N, BA 300 N s (the paper's rule): omega ~ 1e4 rad/s on 4 kg.
struct Outcome {
  bool finite = true;
  double energy_growth = 0;  // max (E(t) - E0) / E0
};

Outcome run_at(const model::Model& m, Rig& rig, double dt, double EA) {
  const int nv = m.n_pos;
  StateVec x = rig.sys().initial_state();
  x.segment<3>(nv + m.points[0].state_offset) = Vec3(0.05, 0.5, -0.1);
  auto st = stepper("lsrk54", dt);
  const double e0 = mechanics(m, x, EA).energy;
  Outcome r;
  for (int k = 0; k * dt < 0.5; ++k) {
    st->step(rig.sys(), k * dt, x);
    const double e = mechanics(m, x, EA).energy;
    if (!std::isfinite(e)) {
      r.finite = false;
      break;
    }
    r.energy_growth = std::max(r.energy_growth, (e - e0) / e0);
  }
  return r;
}

TEST(AutoStep, CoversChordsThatAreSlackAtTheStart) {
  const double EA = 1e8, BA = 300;
  DeckText deck = free_bnes(false, EA, BA);
  deck.points = {point_row(1, "Free", {0, 0.031049457, kZc}, kM, 0, 0, 0)};
  Rig rig(deck.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  const StateVec x0 = rig.sys().initial_state();
  const auto plan = integrate::plan_auto_scheme(rig.sys(), x0, std::nullopt, 0.05);
  // The step the Jacobian alone would give.
  const double dt_jacobian =
      integrate::kAutoStabilityFraction * integrate::kLsrk54RealStabilityLimit / plan.spectral_radius;
  std::printf("rho(J) %.4g 1/s -> dt %.3g s; chord bound %.4g 1/s -> auto dt %.3g s\n", plan.spectral_radius,
              dt_jacobian, plan.chord_rate, plan.dt);
  EXPECT_GT(plan.chord_rate, 0);
  EXPECT_LT(plan.dt, dt_jacobian);
  // At auto's step the damped chords can only lose energy (nothing else acts).
  const Outcome ok = run_at(m, rig, plan.dt, EA);
  EXPECT_TRUE(ok.finite);
  EXPECT_LT(ok.energy_growth, 1e-6);
  // At the Jacobian's step the first taut chord makes it blow up.
  const Outcome bad = run_at(m, rig, dt_jacobian, EA);
  std::printf("auto step: energy growth %.2e; Jacobian step: %s, growth %.2e\n", ok.energy_growth,
              bad.finite ? "finite" : "non-finite", bad.energy_growth);
  EXPECT_TRUE(!bad.finite || bad.energy_growth > 1.0);
}

// With sliders, auto splits their chords off: the step is 0.6 of the split
// cable flow's stable step whatever the chords' EA, and the paper's deck with
// EA 1e10 N chords runs at it. The same step without the split (lsrk54 with the
// chords in the step) is measured to follow the masses poorly
// (verify_bnes_test, StiffChordsAtTheCablesStep...), not to diverge, so this
// test asks for the step and a finite, bounded run.
TEST(AutoStep, WithSlidersSplitsTheChordsAndTakesTheCablesStep) {
  auto d = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_bnes3.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  double dt_at[2] = {0, 0};
  const double EA[2] = {1e6, 1e10};  // N; BA = max(EA / 1e6, 300), the paper's rule
  for (int run = 0; run < 2; ++run) {
    deck::Deck deck = *d;
    for (const char* t : {"bungee1", "bungee2", "bungee3"}) {
      ASSERT_TRUE(deck::apply_override(deck, std::string("line_type.") + t + ".EA", EA[run]).ok());
      ASSERT_TRUE(deck::apply_override(deck, std::string("line_type.") + t + ".BA", std::max(EA[run] / 1e6, 300.0)).ok());
    }
    Rig rig(deck);
    ASSERT_TRUE(rig.ok()) << rig.error();
    rig.model().viv_memory_in_state = true;
    physics::System sys(rig.model());
    const auto plan = integrate::plan_auto_scheme(sys, sys.initial_state(), std::nullopt, 0.05);
    EXPECT_TRUE(plan.split);
    EXPECT_EQ(plan.chord_rate, 0.0);
    EXPECT_NEAR(plan.dt,
                integrate::kBnesStepFraction * integrate::kAutoStabilityFraction *
                    integrate::kLsrk54RealStabilityLimit / plan.spectral_radius,
                1e-15);
    dt_at[run] = plan.dt;
    std::printf("EA %.0e: rho(J) of the split cable flow %.4g 1/s, auto dt %.4g s\n", EA[run], plan.spectral_radius,
                plan.dt);
  }
  // The chords do not set the step: EA 1e6 and 1e10 within 1 % of each other
  // (the bare cable's rho(J) is 8617 1/s, docs/solver-model.md).
  EXPECT_NEAR(dt_at[1] / dt_at[0], 1.0, 0.01);
  // And the EA 1e10 deck runs at it: 2 s of P1 (the current ramps up over 2 s).
  deck::Deck deck = *d;
  for (const char* t : {"bungee1", "bungee2", "bungee3"}) {
    ASSERT_TRUE(deck::apply_override(deck, std::string("line_type.") + t + ".EA", 1e10).ok());
    ASSERT_TRUE(deck::apply_override(deck, std::string("line_type.") + t + ".BA", 1e4).ok());
  }
  auto cur = current::read_deck_current(deck);
  ASSERT_TRUE(cur.ok()) << cur.error().message;
  solver::RunSettings rs;
  rs.t_end = 2.0;
  rs.scheme = "auto";
  auto r = solver::simulate(deck, *cur, rs);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->status, solver::RunStatus::Ok) << r->reason;
  EXPECT_NEAR(r->dt, dt_at[1], 0.01 * dt_at[1]);
  std::printf("EA 1e10, 2 s: %lld steps of %.4g s, P2P %.4f %.4f %.4f m\n", static_cast<long long>(r->steps), r->dt,
              r->P2P[0], r->P2P[1], r->P2P[2]);
}

}  // namespace
}  // namespace vivfarm::verify
