// Statics of a lumped-mass line (docs/verification.md, "Static tension"):
// a vertical line carrying an end mass against its weight, and a catenary
// between two fixed points against the discrete chain's exact equilibrium and
// the continuous elastic catenary.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/output/main_channels.hpp"
#include "solver/run/initial_condition.hpp"
#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRho = 1025;  // kg/m^3
constexpr double kG = 9.81;    // m/s^2

// A heavy line (chain-like, so that weight dominates buoyancy), no damping,
// no bending, no drag: the relaxation alone brings it to rest.
constexpr double kD = 0.05;    // m
constexpr double kW = 20.0;    // kg/m
constexpr double kEA = 1.0e5;  // N

// Relaxed by the solver's static initial condition (ICgenDynamic 0: kinetic damping) for at most
// `t_max` s, until the RMS acceleration at rest is below 1e-9 m/s^2 (threshIC g).
std::vector<std::string> still_water_options(double t_max) {
  return {"rk4 tScheme",           "0.002 dtM",      "100 WtrDpth",
          num(kRho) + " WtrDnsty", num(kG) + " g",   "0 Currents",
          num(t_max) + " TmaxIC",  "0 ICgenDynamic", num(1e-9 / kG) + " threshIC"};
}

run::RelaxationReport relax(Rig& rig, StateVec& x) {
  return run::make_initial_state(rig.sys(), rig.deck().options,
                                 {run::StepRule::DeckDtM, rig.deck().options.dtM}, 0.05, x);
}

double wet_weight_per_length() { return (kW - kRho * kPi / 4 * kD * kD) * kG; }  // N/m

double segment_tension(const physics::LineWork& w, const model::LineModel& line, int j) {
  const double l = line.seg_length;
  return line.EA * (w.lstr[static_cast<size_t>(j)] - l) / l;
}

TEST(StaticTension, VerticalLineCarriesItsWetWeightAndTheEndMass) {
  constexpr double L = 10.0;  // m
  constexpr int N = 20;
  constexpr double M = 50.0, V = 0.01;  // kg, m^3: the end mass
  DeckText d;
  d.line_types = {line_type("chain", kD, kW, kEA, 0, 0, 0, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -2}, 0, 0, 0, 0),
              point_row(2, "Free", {0, 0, -2 - L}, M, V, 0, 0)};
  d.lines = {line_row(1, "chain", "1", "2", L, N)};
  d.options = still_water_options(200);
  Rig rig(d.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  StateVec x;
  const auto r = relax(rig, x);
  ASSERT_TRUE(r.converged) << "residual " << r.residual << " m/s^2 after " << r.t_used << " s";

  // Segment j carries everything below its own length: the end mass and
  // nodes j+1..N, i.e. line length L - l/2 - j l (node N stands for half a
  // segment). Exact for the lumped model.
  const auto& line = rig.model().lines[0];
  const auto& w = rig.sys().lines()[0];
  const double wet = wet_weight_per_length();
  const double Wp = (M - kRho * V) * kG;
  const double l = L / N;
  for (int j = 0; j < N; ++j) {
    const double expected = Wp + wet * (L - l / 2 - j * l);
    EXPECT_NEAR(segment_tension(w, line, j), expected, 1e-6 * expected) << "segment " << j;
  }
  // The anchor holds the total wet weight: line and end mass.
  const double total = wet * L + Wp;
  EXPECT_NEAR(w.force[0].norm(), total, 1e-6 * total);
  EXPECT_NEAR(w.force[0].z(), -total, 1e-6 * total);
}

// The discrete chain between two supports at the same height: N segments,
// N - 1 internal nodes of wet weight W = w l each (the end nodes' halves rest
// on the supports). H is the same in every segment; segment j's vertical force
// is W ((N-1)/2 - j) by symmetry; its stretched length l (1 + T_j / EA).
// H is the root of the span equation sum_j lambda_j H / T_j = X.
struct ChainEquilibrium {
  double H = 0;           // N
  std::vector<double> T;  // N, segment tensions
  double sag = 0;         // m, depth of the middle node below the supports (N even)
};

ChainEquilibrium discrete_chain(double X, double L, int N, double wet, double EA) {
  const double l = L / N, W = wet * l;
  const auto tensions = [&](double H) {
    std::vector<double> T(static_cast<size_t>(N));
    for (int j = 0; j < N; ++j) T[static_cast<size_t>(j)] = std::hypot(H, W * ((N - 1) / 2.0 - j));
    return T;
  };
  const auto span = [&](double H) {
    double s = 0;
    for (double T : tensions(H)) s += l * (1 + T / EA) * H / T;
    return s;
  };
  double lo = 1e-6, hi = 1e7;  // span(H) increases with H
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (span(mid) < X ? lo : hi) = mid;
  }
  ChainEquilibrium c{0.5 * (lo + hi), tensions(0.5 * (lo + hi)), 0};
  for (int j = 0; j < N / 2; ++j) {
    const double Tj = c.T[static_cast<size_t>(j)];
    c.sag += l * (1 + Tj / EA) * W * ((N - 1) / 2.0 - j) / Tj;
  }
  return c;
}

// The continuous elastic catenary (Irvine, Cable Structures, 1981, eq. 2.9):
// with s the unstretched arc length from the lowest point,
// x(s) = (H/w) asinh(w s / H) + H s / EA, z(s) = (H/w)(sqrt(1 + (w s/H)^2) - 1) + w s^2 / (2 EA).
struct Catenary {
  double H = 0;          // N, horizontal tension
  double sag = 0;        // m, depth of the lowest point below the supports
  double T_support = 0;  // N
};

Catenary elastic_catenary(double X, double L, double wet, double EA) {
  const auto half_span = [&](double H) { return H / wet * std::asinh(wet * L / 2 / H) + H * L / 2 / EA; };
  double lo = 1e-6, hi = 1e7;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (half_span(mid) < X / 2 ? lo : hi) = mid;
  }
  Catenary c;
  c.H = 0.5 * (lo + hi);
  const double s = L / 2, ws = wet * s;
  c.sag = c.H / wet * (std::sqrt(1 + (ws / c.H) * (ws / c.H)) - 1) + wet * s * s / (2 * EA);
  c.T_support = std::hypot(c.H, ws);
  return c;
}

// A held point's own weight and buoyancy count in its net force (as MoorDyn's Point::doRHS
// sums a Coupled point's; for a Fixed one MoorDyn writes 0, docs/outputs.md); a Free point's F
// channels are refused (its own equation is the System's).
TEST(StaticTension, APointsForceChannelAddsItsOwnWeightAndRefusesAFreePoint) {
  DeckText d;
  d.line_types = {line_type("chain", kD, kW, kEA, 0, 0, 0, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {0, 0, -2}, 3.0, 0.001, 0, 0),
              point_row(2, "Free", {0, 0, -7}, 5, 0, 0, 0)};
  d.lines = {line_row(1, "chain", "1", "2", 5.0, 5)};
  d.options = still_water_options(1);
  Rig rig(d.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const StateVec x = rig.sys().initial_state();
  StateVec dx;
  rig.sys().derivative(0.0, x, dx, {});
  deck::Deck with_outputs = rig.deck();
  with_outputs.outputs = {"POINT1FZ"};
  auto channels = output::resolve_main_channels(with_outputs, rig.model());
  ASSERT_TRUE(channels) << channels.error().message;
  const double own = (kRho * 0.001 - 3.0) * kG;  // N, buoyancy minus weight
  EXPECT_NEAR((*channels)[0].read(0.0, rig.sys(), x), rig.sys().lines()[0].force[0].z() + own, 1e-9);
  with_outputs.outputs = {"POINT2FZ"};
  auto free_point = output::resolve_main_channels(with_outputs, rig.model());
  ASSERT_FALSE(free_point);
  EXPECT_NE(free_point.error().message.find("the net force of a Free point"), std::string::npos)
      << free_point.error().message;
}

TEST(StaticTension, CatenaryBetweenTwoSupportsMatchesTheChainAndTheElasticCatenary) {
  constexpr double X = 10.0, L = 12.0;  // m: span and unstretched length
  constexpr int N = 24;                 // 0.5 m segments
  constexpr double z0 = -10.0;          // m, both supports
  DeckText d;
  d.line_types = {line_type("chain", kD, kW, kEA, 0, 0, 0, 1.0, 0, 0)};
  d.points = {point_row(1, "Fixed", {-X / 2, 0, z0}, 0, 0, 0, 0),
              point_row(2, "Fixed", {X / 2, 0, z0}, 0, 0, 0, 0)};
  d.lines = {line_row(1, "chain", "1", "2", L, N)};
  d.options = still_water_options(400);
  Rig rig(d.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  StateVec x;  // from straight and slack: it falls into the catenary
  const auto r = relax(rig, x);
  ASSERT_TRUE(r.converged) << "residual " << r.residual << " m/s^2 after " << r.t_used << " s";

  const auto& line = rig.model().lines[0];
  const auto& w = rig.sys().lines()[0];
  const double wet = wet_weight_per_length();
  const ChainEquilibrium chain = discrete_chain(X, L, N, wet, kEA);
  // 1) The lumped model's equilibrium is the discrete chain's, to the
  //    relaxation's residual (1e-9 m/s^2 on ~10 kg nodes: ~1e-8 N).
  for (int j = 0; j < N; ++j) {
    const double Tj = chain.T[static_cast<size_t>(j)];
    EXPECT_NEAR(segment_tension(w, line, j), Tj, 1e-7 * Tj) << "segment " << j;
    const double Hj = segment_tension(w, line, j) * w.qs[static_cast<size_t>(j)].x();
    EXPECT_NEAR(Hj, chain.H, 1e-7 * chain.H) << "segment " << j;
  }
  const double mid_sag = z0 - w.r[static_cast<size_t>(N / 2)].z();
  EXPECT_NEAR(mid_sag, chain.sag, 1e-7 * chain.sag);
  // 2) Against the continuous catenary. The lumped chain converges to it as
  //    (l/a)^2, a = H/w the catenary parameter (4.5 m here, so (l/a)^2 = 1.2 %);
  //    the bound (l/a)^2 / 6 = 0.2 % is that order of magnitude. For N = 24
  //    the chain's own H, support force and sag are 0.05 %, 0.02 % and 0.09 %
  //    from the catenary. Leaving out buoyancy (10 % of the weight) or the
  //    stretch (H L / 2 EA is 1 % of the span) would move them by percents.
  const Catenary cat = elastic_catenary(X, L, wet, kEA);
  const double a = cat.H / wet, l = L / N;
  const double tol = (l / a) * (l / a) / 6;
  const double support = w.force[0].norm();
  std::printf("H: chain %.6f, model %.6f, catenary %.6f N (tolerance %.3f %%)\n", chain.H,
              segment_tension(w, line, 0) * w.qs[0].x(), cat.H, 100 * tol);
  std::printf("support force: model %.6f, catenary %.6f N; sag: model %.6f, chain %.6f, catenary %.6f m\n",
              support, cat.T_support, mid_sag, chain.sag, cat.sag);
  EXPECT_NEAR(chain.H, cat.H, tol * cat.H);
  EXPECT_NEAR(support, cat.T_support, tol * cat.T_support);
  EXPECT_NEAR(mid_sag, cat.sag, tol * cat.sag);
  // Vertical equilibrium of the whole line: the two supports carry its wet weight.
  const double up = -(w.force[0].z() + w.force[static_cast<size_t>(N)].z());
  EXPECT_NEAR(up, wet * L, 1e-7 * wet * L);

  // MoorDyn's POINT<n>F channels, the force the line puts on each support (massless points):
  // the chain's H inward and half the wet weight down each, by symmetry; T its magnitude.
  deck::Deck with_outputs = rig.deck();
  with_outputs.outputs = {"POINT1FX", "POINT1FZ", "POINT2FX", "POINT2FZ", "POINT2T", "POINT1FY"};
  auto channels = output::resolve_main_channels(with_outputs, rig.model());
  ASSERT_TRUE(channels) << channels.error().message;
  std::vector<double> v;
  for (const auto& c : *channels) v.push_back(c.read(0.0, rig.sys(), x));
  EXPECT_NEAR(v[0], chain.H, 1e-7 * chain.H);
  EXPECT_NEAR(v[2], -chain.H, 1e-7 * chain.H);
  EXPECT_NEAR(v[1], -wet * L / 2, 1e-7 * wet * L);
  EXPECT_NEAR(v[3], -wet * L / 2, 1e-7 * wet * L);
  EXPECT_NEAR(v[4], std::hypot(chain.H, wet * L / 2), 1e-7 * wet * L);
  EXPECT_EQ(v[5], 0.0);  // nothing acts out of the line's plane
}

}  // namespace
}  // namespace vivfarm::verify
