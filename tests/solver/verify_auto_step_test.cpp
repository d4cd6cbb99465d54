// The auto scheme's step (integrate/auto_scheme.hpp, docs/solver-model.md):
// stable where the Jacobian at t = 0 cannot see the fastest modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include "solver/current/current_reader.hpp"
#include "solver/deck/deck_override.hpp"
#include "solver/deck/deck_reader.hpp"
#include "solver/integrate/auto_scheme.hpp"
#include "solver/integrate/low_storage_rk.hpp"
#include "solver/run/initial_condition.hpp"
#include "solver/run/simulate.hpp"
#include "tests/solver/verify_free_bnes.hpp"

namespace vivfarm::verify {
namespace {

// The BNES without a slider, the mass at the dead band's edge (both chords
// exactly at natural length) and moving outwards: at t = 0 the tension-only
// chords are invisible to the Jacobian; a moment later they are taut. EA 1e8 N,
// BA 300 N s (the paper's rule): omega ~ 1e4 rad/s on 4 kg. No gravity, no
// water: the damped chords can only take energy out.
struct Outcome {
  bool finite = true;
  double energy_growth = 0;  // max (E(t) - E0) / E0
};

const Vec3 kPointAtEdge(0, 0.031049457, kZc);  // m: both chords at 0.5 m
const Vec3 kPointVelocity(0.05, 0.5, -0.1);    // m/s

// The rod held (Fixed): its chords' mass stays in the step, bounded by
// physics/chord_points. Energy of the point and its chords from the state.
double held_rod_energy(const model::Model& m, const StateVec& x, double EA) {
  const Vec3 p = x.segment<3>(m.points[0].state_offset), v = x.segment<3>(m.n_pos + m.points[0].state_offset);
  double e = 0.5 * kM * v.squaredNorm();
  for (const double z : {kZc + kL, kZc - kL}) {
    const double st = std::max(0.0, (p - Vec3(0, 0, z)).norm() - kL0);
    e += 0.5 * EA * st * st / kL0;
  }
  return e;
}

Outcome run_at(const std::string& scheme, const model::Model& m, Rig& rig, double dt, double EA, bool held) {
  const int nv = m.n_pos;
  StateVec x = rig.sys().initial_state();
  x.segment<3>(nv + m.points[0].state_offset) = kPointVelocity;
  auto st = stepper(scheme, dt);
  const auto energy = [&] { return held ? held_rod_energy(m, x, EA) : mechanics(m, x, EA).energy; };
  const double e0 = energy();
  Outcome r;
  for (int k = 0; k * dt < 0.5; ++k) {
    st->step(rig.sys(), k * dt, x);
    const double e = energy();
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
  deck.rods = {rod_row(1, "bnesrod", "Fixed", {0, 0, kZc + kL}, {0, 0, kZc - kL}, 2)};
  deck.points = {point_row(1, "Free", kPointAtEdge, kM, 0, 0, 0)};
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
  EXPECT_FALSE(plan.split);  // a held rod carries nothing
  EXPECT_GT(plan.chord_rate, 0);
  EXPECT_LT(plan.dt, dt_jacobian);
  const Outcome ok = run_at("lsrk54", m, rig, plan.dt, EA, true);
  EXPECT_TRUE(ok.finite);
  EXPECT_LT(ok.energy_growth, 1e-6);
  // At the Jacobian's step the first taut chord makes it blow up.
  const Outcome bad = run_at("lsrk54", m, rig, dt_jacobian, EA, true);
  std::printf("auto step: energy growth %.2e; Jacobian step: %s, growth %.2e\n", ok.energy_growth,
              bad.finite ? "finite" : "non-finite", bad.energy_growth);
  EXPECT_TRUE(!bad.finite || bad.energy_growth > 1.0);
}

// The same mass hung from a free rod: auto carries it on the rod in the split
// (physics/carried_points.hpp), the chords leave the step, and at that step
// (1e-3 s here: nothing else in the system has a rate) the damped chords still
// only take energy out. The chords' damping acts slack or taut, so it bounds
// the sub-steps even while they are slack: without that, this run gained 950
// times its energy.
TEST(AutoStep, CarriesAMassOnChordsFromAFreeRodInTheSplit) {
  const double EA = 1e10, BA = 1e4;  // N, N s: the stiffest of the paper's designs
  DeckText deck = free_bnes(false, EA, BA);
  deck.points = {point_row(1, "Free", kPointAtEdge, kM, 0, 0, 0)};
  Rig rig(deck.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto plan = integrate::plan_auto_scheme(rig.sys(), rig.sys().initial_state(), std::nullopt, 0.05);
  std::printf("rho(J) of the split flow %.4g 1/s, auto dt %.3g s\n", plan.spectral_radius, plan.dt);
  EXPECT_TRUE(plan.split);
  EXPECT_EQ(plan.chord_rate, 0.0);
  // The chords' own step would be 0.8 x 3.34 / (1.4e5 x sqrt 2) ~ 1.3e-5 s.
  EXPECT_GT(plan.dt, 1e-4);
  const Outcome ok = run_at("lsrk54-split", rig.model(), rig, plan.dt, EA, false);
  std::printf("split at the auto step: energy growth %.2e\n", ok.energy_growth);
  EXPECT_TRUE(ok.finite);
  EXPECT_LT(ok.energy_growth, 1e-6);
}

// The example deck with its three BNES chords' EA set and BA by the paper's
// rule, max(EA / 1e6, 300) N s.
deck::Deck with_chord_ea(deck::Deck deck, double EA) {
  for (const char* t : {"bungee1", "bungee2", "bungee3"}) {
    EXPECT_TRUE(deck::apply_override(deck, std::string("line_type.") + t + ".EA", EA).ok());
    EXPECT_TRUE(
        deck::apply_override(deck, std::string("line_type.") + t + ".BA", std::max(EA / 1e6, 300.0)).ok());
  }
  return deck;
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
    const deck::Deck deck = with_chord_ea(*d, EA[run]);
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
    std::printf("EA %.0e: rho(J) of the split cable flow %.4g 1/s, auto dt %.4g s\n", EA[run],
                plan.spectral_radius, plan.dt);
  }
  // The chords do not set the step: EA 1e6 and 1e10 within 1 % of each other
  // (the bare cable's rho(J) is 8617 1/s, docs/solver-model.md).
  EXPECT_NEAR(dt_at[1] / dt_at[0], 1.0, 0.01);
  // And the EA 1e10 deck runs at it: 2 s of P1 (the current ramps up over 2 s).
  const deck::Deck deck = with_chord_ea(*d, 1e10);  // BA 1e4 N s
  auto cur = current::read_deck_current(deck);
  ASSERT_TRUE(cur.ok()) << cur.error().message;
  run::RunSettings rs;
  rs.t_end = 2.0;
  rs.scheme = "auto";
  auto r = run::simulate(deck, *cur, rs);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->status, run::RunStatus::Ok) << r->reason;
  EXPECT_NEAR(r->dt, dt_at[1], 0.01 * dt_at[1]);
  std::printf("EA 1e10, 2 s: %lld steps of %.4g s, P2P %.4f %.4f %.4f m\n", static_cast<long long>(r->steps),
              r->dt, r->P2P[0], r->P2P[1], r->P2P[2]);
}

// The y of every internal node of the cable lines, every 0.01 s over t_end,
// stepping the deck with `scheme` at dt (which must divide 0.01 s).
std::vector<std::vector<double>> cable_y(const deck::Deck& deck, const current::CurrentField& current,
                                         const std::string& scheme, double dt, double t_end) {
  Rig rig(deck, current);
  EXPECT_TRUE(rig.ok()) << rig.error();
  rig.model().viv_memory_in_state = true;  // auto's and rk4c's continuous VIV memory
  physics::System sys(rig.model());
  StateVec x;
  run::make_initial_state(sys, deck.options, {run::StepRule::DeckDtM, dt}, 0.05, x);
  auto st = stepper(scheme, dt, true);
  const auto& m = rig.model();
  const auto sample = [&] {
    std::vector<double> y;
    for (size_t k = 0; k < m.lines.size(); ++k) {
      if (!m.lines[k].is_cable) continue;
      for (int i = 1; i < m.lines[k].n_segs; ++i) y.push_back(x[node_offset(m, static_cast<int>(k), i) + 1]);
    }
    return y;
  };
  const int per_row = static_cast<int>(std::lround(0.01 / dt));
  EXPECT_NEAR(per_row * dt, 0.01, 1e-12);
  std::vector<std::vector<double>> out{sample()};
  for (int k = 0; (k + 1) * dt <= t_end + 1e-12; ++k) {
    st->step(sys, k * dt, x);
    if ((k + 1) % per_row == 0) out.push_back(sample());
  }
  return out;
}

// Worst |y - y_ref| over the rows up to t, as a fraction of the peak |y_ref|.
double worst_y(const std::vector<std::vector<double>>& y, const std::vector<std::vector<double>>& ref,
               double t) {
  double peak = 0, worst = 0;
  for (const auto& row : ref)
    for (const double v : row) peak = std::max(peak, std::abs(v));
  for (size_t r = 0; r < ref.size() && r <= static_cast<size_t>(std::lround(t / 0.01)); ++r)
    for (size_t i = 0; i < ref[r].size(); ++i) worst = std::max(worst, std::abs(y[r][i] - ref[r][i]));
  return worst / peak;
}

// The paper's deck without its SLIDERS section (MoorDyn's model: the BNES
// masses are free points on their chords) at EA 1e10 N: auto carries the
// masses in the split at the cable's step, and follows fine RK4.
TEST(AutoStep, WithoutSlidersCarriesTheChordMassesAtTheCablesStep) {
  auto d = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_bnes3.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  deck::Deck deck = with_chord_ea(*d, 1e10);  // BA 1e4 N s
  deck.sliders.clear();
  auto cur = current::read_deck_current(deck);
  ASSERT_TRUE(cur.ok()) << cur.error().message;
  Rig rig(deck, *cur);
  ASSERT_TRUE(rig.ok()) << rig.error();
  rig.model().viv_memory_in_state = true;
  physics::System sys(rig.model());
  const auto plan = integrate::plan_auto_scheme(sys, sys.initial_state(), std::nullopt, 0.05);
  std::printf("no sliders, EA 1e10: %s\n", integrate::describe_auto_plan(plan).c_str());
  EXPECT_TRUE(plan.split);
  EXPECT_EQ(plan.chord_rate, 0.0);
  // The split cable flow's step, as with sliders (8777 1/s there): the masses'
  // own step would be 1.9e-5 s.
  EXPECT_NEAR(plan.spectral_radius, 8777, 0.01 * 8777);

  // 2 s of P1 (the current ramps up over them) at 2.5e-4 s, the auto step
  // rounded down to divide the 0.01 s rows, against RK4 at 1e-5 s (the
  // benchmark's fine reference for this deck), and that reference's own
  // sensitivity: the same with the current scaled by 1 + 1e-4.
  const double t_end = 2.0;
  const auto fine = cable_y(deck, *cur, "rk4c", 1e-5, t_end);
  const auto moved = cable_y(deck, cur->scaled(1 + 1e-4), "rk4c", 1e-5, t_end);
  const auto split = cable_y(deck, *cur, "lsrk54-split", 2.5e-4, t_end);
  for (const double t : {1.0, 2.0})
    std::printf(
        "cable y over [0, %.0f] s, worst of peak: split %.3f %%, fine with the current x (1 + 1e-4) %.3f "
        "%%\n",
        t, 100 * worst_y(split, fine, t), 100 * worst_y(moved, fine, t));
  // Measured over every cable node: the split 0.043 % of peak over the first
  // second and 0.50 % over 2 s; the perturbed reference 0.042 % and 0.61 %.
  // The runs are chaotic (any difference grows ~15 times a second), so these
  // are draws: at the auto step itself, 2.548e-4 s, the three sensors were
  // 0.03-0.09 % and 1.0-1.8 % off. Bounds: 0.5 % over 1 s (issue 2's 1 %
  // accuracy with a factor 2 of margin) and over 2 s 5 %, the bound issue 2
  // sets for the y series against MoorDyn.
  EXPECT_LT(worst_y(split, fine, 1.0), 0.005);
  EXPECT_LT(worst_y(split, fine, 2.0), 0.05);
}

}  // namespace
}  // namespace vivfarm::verify

namespace vivfarm::verify {
namespace {

// An undamped chain (BA 0, no drag) taut under a 50 kg end mass: its largest
// eigenvalues are an imaginary pair, where lsrk54 is stable to |h omega| 3.3407,
// not to the real axis' 4.6567 (both from its stability polynomial).
std::string undamped_chain() {
  DeckText d;
  d.line_types = {line_type("chain", 0.05, 20, 1e5, 0, 0, 0, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -2}, 0, 0, 0, 0),
              point_row(2, "Free", {0, 0, -12}, 50, 0.01, 0, 0)};
  d.lines = {line_row(1, "chain", "1", "2", 10, 20)};
  d.options = {"rk4 tScheme", "0.002 dtM", "100 WtrDpth", "0 Currents", "0 TmaxIC"};
  return d.str();
}

TEST(AutoStep, Lsrk54sStabilityRadiusIsItsPolynomials) {
  EXPECT_NEAR(integrate::lsrk54_stability_radius(std::numbers::pi), integrate::kLsrk54RealStabilityLimit,
              2e-4);
  EXPECT_NEAR(integrate::lsrk54_stability_radius(std::numbers::pi / 2), integrate::kLsrk54ImagStabilityLimit,
              2e-4);
}

TEST(AutoStep, AnUndampedChainStepsWithinTheImaginaryLimit) {
  auto deck = deck::read_deck_text(undamped_chain(), "chain.dat");
  ASSERT_TRUE(deck.ok()) << deck.error().message;
  const auto run = [&](const std::string& scheme, std::optional<double> dt) {
    run::RunSettings s;
    s.t_end = 10;
    s.window_b = 10;
    s.sensor_z = {-7};
    s.scheme = scheme;
    s.dt = dt;
    auto r = run::simulate(*deck, current::CurrentField{}, s);
    EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
    return r.ok() ? *r : run::RunResult{};
  };
  const run::RunResult a = run("auto", std::nullopt);
  std::printf("auto: %s\n", a.scheme_detail.c_str());
  EXPECT_EQ(a.status, run::RunStatus::Ok);
  // The chain's top axial mode, 2 sqrt(EA / (l m)) with l 0.5 m and m 10 kg: 283 1/s; the
  // step stays within 0.9 of the imaginary limit over it.
  const double top_mode = 2 * std::sqrt(1e5 / (0.5 * 10));
  EXPECT_LE(a.dt,
            integrate::kDirectionMargin * integrate::kLsrk54ImagStabilityLimit / top_mode * (1 + 1e-12));
  // The step of the real-axis rule on its rho(J) (198.8 1/s) is unstable here: auto's step
  // before the rule looked at the eigenvalues' direction.
  const run::RunResult real_rule =
      run("lsrk54", integrate::kAutoStabilityFraction * integrate::kLsrk54RealStabilityLimit / 198.8);
  EXPECT_EQ(real_rule.status, run::RunStatus::Diverged);
}

TEST(AutoStep, AModelWithNothingFreeRuns) {
  // One segment between two fixed points: the state is empty, there is no mode to bound the
  // step (the power iteration read an empty vector), and nothing moves.
  DeckText d;
  d.line_types = {line_type("chain", 0.05, 20, 1e5, 0, 0, 0, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -2}, 0, 0, 0, 0), point_row(2, "Fixed", {0, 0, -12}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "chain", "1", "2", 10, 1)};
  d.options = {"rk4 tScheme", "0.002 dtM", "100 WtrDpth", "0 Currents", "0 TmaxIC"};
  auto deck = deck::read_deck_text(d.str(), "held.dat");
  ASSERT_TRUE(deck.ok()) << deck.error().message;
  run::RunSettings s;
  s.t_end = 0.5;
  s.window_b = 0.5;
  s.scheme = "auto";
  s.sensors_must_measure = false;  // every node is held: the sensors warn
  auto r = run::simulate(*deck, current::CurrentField{}, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->status, run::RunStatus::Ok);
  EXPECT_GE(r->steps, 1);
  EXPECT_TRUE(std::isfinite(r->dt) && r->dt > 0) << r->dt;
  EXPECT_EQ(r->E_VIV, 0.0);
  EXPECT_EQ(r->E_drag, 0.0);
}

TEST(AutoStep, AChordFarTooShortForItsMassDivergesAndSaysWhy) {
  // cable_bnes3.dat with one chord of 1e-9 m instead of 0.5 m: its rate sqrt(EA / (l0 m)),
  // about 1.6e7 1/s, needs millions of sub-steps in one cable step. The split flow gives up
  // at kMaxChordSubsteps (it looped for minutes) and the run says why it diverged.
  auto d = deck::read_deck_file(std::string(VIVFARM_SOURCE_DIR) + "/examples/decks/p1/cable_bnes3.dat");
  ASSERT_TRUE(d.ok()) << d.error().message;
  deck::Deck deck = *d;
  auto chord = std::find_if(deck.lines.begin(), deck.lines.end(),
                            [](const deck::Line& l) { return l.type == "bungee1"; });
  ASSERT_NE(chord, deck.lines.end());
  chord->unstretched_length = 1e-9;
  run::RunSettings s;
  s.t_end = 0.01;
  s.window_b = 0.01;
  s.scheme = "auto";
  auto r = run::simulate(deck, current::CurrentField{}, s);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->status, run::RunStatus::Diverged);
  EXPECT_NE(r->reason.find("needed more than 100000 sub-steps"), std::string::npos) << r->reason;
}

}  // namespace
}  // namespace vivfarm::verify
