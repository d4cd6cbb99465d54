// The auto scheme's step (integrate/auto_scheme.hpp, docs/solver-model.md):
// stable where the Jacobian at t = 0 cannot see the fastest modes.
#include <gtest/gtest.h>

#include <cmath>

#include "integrate/auto_scheme.hpp"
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

}  // namespace
}  // namespace vivfarm::verify
