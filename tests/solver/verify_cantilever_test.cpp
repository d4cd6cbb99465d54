// A cantilever: a line clamped to a fixed rod's end (docs/model-equations.md
// section 2.3, the clamp), free at its tip, sagging under its own submerged
// weight. Its static shape, from the initial relaxation with ICgenDynamic 0 (the
// static solver), against Euler-Bernoulli: w(x) = q x^2 (6 L^2 - 4 L x + x^2) / (24 EI),
// tip q L^4 / (8 EI). Undamped on purpose (Cd 0), which a dynamic relaxation never
// settles. The lumped-mass bending converges to it at second order in the segment length.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/run/initial_condition.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

constexpr double kL = 10, kD = 0.05, kW = 100, kEI = 1e7, kEA = 1.5e9;  // m, m, kg/m, N m^2, N
constexpr double kRho = 1025, kG = 9.80665;
// N/m: submerged weight per length (MoorDyn's line weight, (w - rho A) g).
const double kQ = (kW - kRho * std::numbers::pi / 4 * kD * kD) * kG;

double euler_bernoulli(double x) { return kQ * x * x * (6 * kL * kL - 4 * kL * x + x * x) / (24 * kEI); }

std::string cantilever_deck(int segs) {
  DeckText d;
  d.line_types = {line_type("beam", kD, kW, kEA, -1, kEI, 0, 0, 0, 0)};
  d.rod_types = {"clamp 0.25 100 0 0 0 0"};
  d.rods = {rod_row(1, "clamp", "Fixed", {-10, 0, -5}, {0, 0, -5}, 1)};  // axis +x, end B at the origin
  d.points = {point_row(1, "Free", {kL, 0, -5}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "beam", "R1B", "1", kL, segs)};
  d.options = {"rk4 tScheme", "1e-5 dtM",  "25 WtrDpth",    "1025 WtrDnsty", "9.80665 g",
               "0 Currents",  "20 TmaxIC", "3e-5 threshIC", "0 ICgenDynamic"};
  return d.str();
}

struct Sag {
  double tip = 0, mid = 0;  // m, downward deflection at x = L and at the node nearest L/2
  double x_mid = 0;         // m
  run::RelaxationReport report;
};

Sag sag(int segs) {
  Rig rig(cantilever_deck(segs));
  EXPECT_TRUE(rig.ok()) << rig.error();
  if (!rig.ok()) return {};
  StateVec x, dx;
  Sag s;
  s.report = run::make_initial_state(rig.sys(), rig.deck().options,
                                     {run::StepRule::DeckDtM, rig.deck().options.dtM}, 0.05, x);
  rig.sys().derivative(0.0, x, dx, {false, 1.0, 0.0, false});
  const auto& r = rig.sys().lines()[0].r;  // nodes 0..N, node 0 at the clamp
  s.tip = -5 - r.back().z();
  s.mid = -5 - r[static_cast<size_t>(segs / 2)].z();
  s.x_mid = r[static_cast<size_t>(segs / 2)].x();
  return s;
}

TEST(Cantilever, StaticSagConvergesToEulerBernoulliAtSecondOrder) {
  const double tip_theory = kQ * std::pow(kL, 4) / (8 * kEI);  // 0.1201 m
  std::vector<double> err, err_mid;
  for (int segs : {10, 20, 40}) {
    const Sag s = sag(segs);
    ASSERT_TRUE(s.report.converged) << segs << " segments: residual " << s.report.residual << " m/s^2 after "
                                    << s.report.t_used << " s";
    const double e = s.tip / tip_theory - 1;
    err.push_back(e);
    const double e_mid = s.mid / euler_bernoulli(s.x_mid) - 1;
    std::printf(
        "%2d segments: tip %.6f m (theory %.6f, %+.3f %%), at x = %.3f m %+.3f %%; relaxed in %.2f s\n", segs,
        s.tip, tip_theory, 100 * e, s.x_mid, 100 * e_mid, s.report.t_used);
    err_mid.push_back(e_mid);  // the shape, not the tip alone
  }
  // Measured: tip +0.99 %, +0.24 %, +0.054 % (orders 2.03, 2.16); at L/2 +1.65 %, +0.41 %, +0.10 %.
  for (size_t i = 0; i + 1 < err.size(); ++i) {
    EXPECT_NEAR(std::log2(err[i] / err[i + 1]), 2.0, 0.3) << "tip, " << i;
    EXPECT_NEAR(std::log2(err_mid[i] / err_mid[i + 1]), 2.0, 0.3) << "L/2, " << i;
  }
  EXPECT_LT(std::abs(err.back()), 2e-3);
}

TEST(Cantilever, ADynamicRelaxationOfTheUndampedBeamSaysItDidNotSettle) {
  // ICgenDynamic 1 relaxes by the motion itself; with no drag and no bending damping the
  // beam keeps swinging, so it stops at TmaxIC unconverged, and says so.
  std::string text = cantilever_deck(10);
  text.replace(text.find("0 ICgenDynamic"), 14, "1 ICgenDynamic");
  text.replace(text.find("20 TmaxIC"), 9, "2 TmaxIC");
  Rig rig(text);
  ASSERT_TRUE(rig.ok()) << rig.error();
  StateVec x;
  const auto rep =
      run::make_initial_state(rig.sys(), rig.deck().options, {run::StepRule::DeckDtM, 1e-5}, 0.05, x);
  EXPECT_TRUE(rep.relaxed);
  EXPECT_FALSE(rep.stationary);
  EXPECT_FALSE(rep.converged);
  EXPECT_NEAR(rep.t_used, 2.0, 1e-5);
}

}  // namespace
}  // namespace vivfarm::verify
