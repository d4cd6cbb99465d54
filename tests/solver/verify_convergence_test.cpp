// Convergence in the time step (docs/verification.md, "Convergence"): on a
// smooth short problem the state converges at each scheme's order (RK4: error
// ratio 16 per halving), the metrics at the order of their own quadrature, and
// with VIV on at first order, the order of its running-RMS memory.
#include <gtest/gtest.h>

#include <cmath>

#include "solver/run/simulate.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

// A taut cable (anchor at -20 m, fairlead at -1 m, 2.7 % pretension) in a
// steady uniform current with a cross-flow part, so that it moves in y. Smooth
// on purpose: every segment stays taut, the relative velocity never vanishes
// (drag |v| v is smooth away from v = 0), the current is uniform in z (no kinks
// of the profile's linear interpolation) and steady (none of the time grid's).
// Soft axial stiffness (EA 1e5 N) keeps the stiffest mode at 150 rad/s, so
// that RK4 is in its asymptotic range from dt = 4e-3 s (omega dt = 0.6) down.
std::string cable_deck(bool viv) {
  DeckText d;
  std::string type = line_type("cable", 0.076, 4.73, 1.0e5, 0, 71e3, 1.2, 1.0, 0, 0);
  if (viv) type += " 1.2 0.08 0.18";  // Cl, dF, cF: 13 columns
  d.line_types = {type};
  d.points = {point_row(1, "Fixed", {0, 0, -20}, 0, 0, 0, 0), point_row(2, "Fixed", {0, 0, -1}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "cable", "1", "2", 18.5, 10)};
  d.options = {"rk4 tScheme", "0.001 dtM", "25 WtrDpth", "1025 WtrDnsty", "9.81 g", "1 Currents", "0 TmaxIC"};
  return d.str();
}

current::CurrentField steady_current() {
  return current::CurrentField::steady({-25, 0}, {{1.0, 0.6, 0}, {1.0, 0.6, 0}});  // m/s
}

constexpr double kTEnd = 1.0;  // s

// Node positions at kTEnd from the scheme at step h.
StateVec positions(const std::string& scheme, double h, bool viv) {
  Rig rig(cable_deck(viv), steady_current());
  EXPECT_TRUE(rig.ok()) << rig.error();
  if (!rig.ok()) return {};
  auto st = stepper(scheme, h, viv);
  StateVec x = rig.sys().initial_state();
  const long n = std::lround(kTEnd / h);
  for (long k = 0; k < n; ++k) st->step(rig.sys(), static_cast<double>(k) * h, x);
  return x.head(rig.model().n_pos);
}

// The same current growing linearly from still water at t = 0 to its full
// speed at kTEnd (one time interval: no kink inside the run).
current::CurrentField ramped_current() {
  return current::CurrentField::dynamic({-25, 0}, {0, 1.0},
                                        {{0, 0, 0}, {0, 0, 0}, {1.0, 0.6, 0}, {1.0, 0.6, 0}});
}

run::RunResult run(double h, bool viv, const std::string& scheme = "rk4",
                   const current::CurrentField& current = steady_current()) {
  auto d = deck::read_deck_text(cable_deck(viv), "cable.dat");
  EXPECT_TRUE(d.ok());
  run::RunSettings s;
  s.t_end = kTEnd;
  s.dt = h;
  s.scheme = scheme;
  s.sensor_z = {-10};
  s.window_b = kTEnd;
  auto r = run::simulate(*d, current, s);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : run::RunResult{};
}

// Observed order from errors at h and h/2.
double order(double e_coarse, double e_fine) { return std::log2(e_coarse / e_fine); }

// Observed order from three solutions at h, h/2, h/4 without a reference
// (Richardson): log2 |Q(h) - Q(h/2)| / |Q(h/2) - Q(h/4)|.
double order3(double q1, double q2, double q3) { return std::log2(std::abs(q1 - q2) / std::abs(q2 - q3)); }

TEST(Convergence, StateConvergesAtEachSchemesOrder) {
  // Reference: RK4 at 6.25e-5 s, whose own error (~1e-14 m by its order) is
  // far below every error measured here.
  const StateVec ref = positions("rk4", 6.25e-5, false);
  ASSERT_GT(ref.size(), 0);
  struct Case {
    const char* scheme;
    double order;           // the scheme's order
    std::vector<double> h;  // s, halving
  };
  const std::vector<Case> cases{{"rk4", 4, {4e-3, 2e-3, 1e-3, 5e-4}},
                                {"lsrk54", 4, {4e-3, 2e-3, 1e-3, 5e-4}},
                                {"rk2", 2, {2e-3, 1e-3, 5e-4}},
                                {"heun", 2, {2e-3, 1e-3, 5e-4}},
                                {"euler", 1, {1e-4, 5e-5, 2.5e-5}}};  // Euler: stable below ~1.5e-4
  for (const auto& c : cases) {
    std::vector<double> err;
    for (double h : c.h) err.push_back((positions(c.scheme, h, false) - ref).cwiseAbs().maxCoeff());
    for (size_t i = 0; i + 1 < err.size(); ++i) {
      const double p = order(err[i], err[i + 1]);
      std::printf("%-5s h %.2e: max position error %.3e m, ratio %.2f, observed order %.2f\n", c.scheme,
                  c.h[i], err[i], err[i] / err[i + 1], p);
      // Measured: RK4 3.85-3.99 (ratios 14.5-15.9), lsrk54 3.95-4.07, RK2 1.91-2.01, Euler 1.00.
      EXPECT_NEAR(p, c.order, 0.5) << c.scheme << " at h " << c.h[i];
    }
  }
}

TEST(Convergence, Rk2IsMoorDynsMidpointAndHeunTheTrapezoid) {
  // On this cable's linear part every two-stage second-order method has the same
  // update, so the orders above cannot tell them apart. One step of each from a
  // state in motion, against the stage formulas evaluated here: rk2 is MoorDyn's
  // RK2 (Time.cpp), x + h f(t + h/2, x + h/2 f(t, x)); heun is
  // x + h/2 (f(t, x) + f(t + h, x + h f(t, x))).
  Rig rig(cable_deck(false), steady_current());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const double h = 2e-3, t = 0.3;
  StateVec x = rig.sys().initial_state();
  auto warm = stepper("rk4", 1e-3);
  for (int k = 0; k < 300; ++k) warm->step(rig.sys(), k * 1e-3, x);  // to t = 0.3 s, moving
  physics::EvalOptions o;
  o.viv_on = false;
  StateVec k1, k2;
  rig.sys().derivative(t, x, k1, o);
  rig.sys().derivative(t + 0.5 * h, StateVec(x + 0.5 * h * k1), k2, o);
  const StateVec midpoint = x + h * k2;
  rig.sys().derivative(t + h, StateVec(x + h * k1), k2, o);
  const StateVec trapezoid = x + 0.5 * h * (k1 + k2);
  // The two differ by far more than rounding, so each comparison below can fail.
  const double apart = (midpoint - trapezoid).cwiseAbs().maxCoeff();
  std::printf("midpoint and trapezoid one step apart by %.3e (state units)\n", apart);
  EXPECT_GT(apart, 1e-9);
  for (const auto& [scheme, expected] : {std::pair{"rk2", &midpoint}, std::pair{"heun", &trapezoid}}) {
    StateVec y = x;
    stepper(scheme, h)->step(rig.sys(), t, y);
    EXPECT_LT((y - *expected).cwiseAbs().maxCoeff(), 1e-6 * apart) << scheme;
  }
}

TEST(Convergence, MetricsConvergeAtTheirQuadraturesOrder) {
  // E_drag is the trapezoid rule over the solver's steps (docs/model-equations.md section 6):
  // O(dt^2) however accurate the state, so its observed order under RK4 is 2
  // (error ratio 4). P2P is the extreme of the accepted states; here the
  // sensor's y rises over the whole second (checked below: P2P = y(T) - y(0)),
  // so it converges like the state, at RK4's order 4. (An extreme inside the
  // window would be sampled to O(dt^2).)
  const std::vector<double> h{2e-3, 1e-3, 5e-4};
  std::vector<run::RunResult> r;
  for (double dt : h) r.push_back(run(dt, false));
  ASSERT_EQ(r.size(), 3u);
  const double pd = order3(r[0].E_drag, r[1].E_drag, r[2].E_drag);
  const double pp = order3(r[0].P2P[0], r[1].P2P[0], r[2].P2P[0]);
  std::printf("E_drag %.9f %.9f %.9f J: order %.2f; P2P %.12f %.12f %.12f m: order %.2f\n", r[0].E_drag,
              r[1].E_drag, r[2].E_drag, pd, r[0].P2P[0], r[1].P2P[0], r[2].P2P[0], pp);
  EXPECT_GT(std::abs(r[2].E_drag), 10.0);  // a real signal: 38.5 J
  EXPECT_NEAR(pd, 2, 0.3);                 // measured 2.00
  EXPECT_NEAR(pp, 4, 0.5);                 // measured 3.9
  // P2P is the sensor's final y: the node nearest -10 m (node 5, at -10.5 m).
  ASSERT_EQ(r[2].sensors.size(), 1u);
  ASSERT_EQ(r[2].sensors[0].node, 5);
  const StateVec x = positions("rk4", 5e-4, false);
  EXPECT_NEAR(r[2].P2P[0], x[3 * (5 - 1) + 1], 1e-12);
  // The converged values are met closely at coarse steps already: the O(dt^2)
  // error of E_drag at dt = 5e-4 is 1e-6 of it.
  EXPECT_NEAR(r[2].E_drag, r[1].E_drag, 1e-5 * std::abs(r[2].E_drag));
}

TEST(Convergence, VivMetricsConvergeAtFirstOrder) {
  // With VIV the running mean squares advance once per step with weight
  // dt / T_rms (an explicit Euler step of the memory, docs/model-equations.md section 4)
  // and use the previous evaluation's acceleration: both O(dt), so the whole
  // run is first order in dt whatever the scheme (error ratio 2).
  const std::vector<double> h{1e-3, 5e-4, 2.5e-4};
  std::vector<run::RunResult> r;
  for (double dt : h) r.push_back(run(dt, true));
  ASSERT_EQ(r.size(), 3u);
  const double pv = order3(r[0].E_VIV, r[1].E_VIV, r[2].E_VIV);
  std::printf("E_VIV %.6f %.6f %.6f J: order %.2f\n", r[0].E_VIV, r[1].E_VIV, r[2].E_VIV, pv);
  EXPECT_GT(r[2].E_VIV, 10.0);  // a real signal: 57.5 J in the first second
  EXPECT_NEAR(pv, 1, 0.3);      // measured 1.06
  // The step-to-step change halves with the step: converging, not drifting.
  EXPECT_LT(std::abs(r[1].E_VIV - r[2].E_VIV), 0.6 * std::abs(r[0].E_VIV - r[1].E_VIV));
}

TEST(Convergence, ContinuousVivMemoryIsFarMoreAccurateThanMoorDynsForm) {
  // The auto model carries Thorsen's mean squares as state (d ms/dt =
  // (y^2 - ms)/T_rms with the same evaluation's acceleration) instead of
  // MoorDyn's once-per-step update with the previous stage's acceleration.
  // Both stay first order here: flow already running at t = 0 meets zero mean
  // squares, where the phase model takes the raw (yd, -ydd) and the normalised
  // phase that follows is singular as t -> 0+. The error is still far smaller:
  // measured, E_VIV moves by 2.2e-2 J between dt 1e-3 and 5e-4 in MoorDyn's
  // form and by 2.5e-3 J (rk4c) and 1.4e-3 J (lsrk54) in the continuous one.
  const auto moved = [](const char* scheme, const current::CurrentField& c) {
    const auto a = run(1e-3, true, scheme, c), b = run(5e-4, true, scheme, c);
    std::printf("%-6s E_VIV %.9f %.9f J\n", scheme, a.E_VIV, b.E_VIV);
    EXPECT_GT(b.E_VIV, 10.0);  // a real signal
    return std::abs(a.E_VIV - b.E_VIV);
  };
  const double md = moved("rk4", steady_current());
  for (const char* scheme : {"rk4c", "lsrk54"}) EXPECT_LT(moved(scheme, steady_current()), md / 5) << scheme;
  // From still water, as in the decks, there is no start-up jump: the
  // continuous form then moves by 2e-6 of E_VIV (measured 2.4e-5 J of 12.4 J
  // under rk4c, 8.6e-5 J under lsrk54). Bound: 2e-5 of it.
  for (const char* scheme : {"rk4c", "lsrk54"}) {
    const double e = run(5e-4, true, scheme, ramped_current()).E_VIV;
    EXPECT_LT(moved(scheme, ramped_current()), 2e-5 * e) << scheme;
  }
}

}  // namespace
}  // namespace vivfarm::verify
