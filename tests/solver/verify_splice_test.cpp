// A free rod spliced into a cable (docs/verification.md, "Rod splice"): two
// bending-stiff lines clamped to the rod's ends, no gravity, no water.
// - Free masses at the far ends: nothing outside acts, so linear and angular
//   momentum are constant; the angular momentum only if the clamped lines'
//   bending moments reach the rod (RunSettings::rod_end_moments, the default).
// - Fixed, pretensioned far ends: the supports do no work, so the energy is
//   constant; again only with the end moments.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

constexpr double kW = 5.0, kEA = 1.0e7, kEI = 200;  // kg/m, N, N m^2
constexpr double kLineLen = 2.0;                    // m, each line
constexpr int kSegs = 4;
constexpr double kRodD = 0.076, kRodW = 4.73, kRodLen = 1.0;  // m, kg/m, m
constexpr double kPointMass = 2.0;                            // kg, each end

struct Mechanics {
  Vec3 P = Vec3::Zero();       // kg m/s
  Vec3 H = Vec3::Zero();       // kg m^2/s, about the origin
  double energy = 0;           // J: kinetic + axial strain + bending
  double min_tension = 1e300;  // N, smallest segment tension (negative: slack)
};

// Work integral of MoorDyn's bending moment EI kappa, kappa = (4 / len) sin(theta/2):
// 8 EI (1 - cos(theta/2)) / len, with len the two segments at an internal node
// and the one segment at a clamped end.
double bending_energy(const Vec3& a, const Vec3& b, double len) {
  const double theta = std::acos(std::clamp(a.dot(b), -1.0, 1.0));
  return 8 * kEI * (1 - std::cos(theta / 2)) / len;
}

Mechanics mechanics(Rig& rig, const StateVec& x) {
  const auto& m = rig.model();
  rig.sys().kinematics(x);
  const int nv = m.n_pos;
  const double l = kLineLen / kSegs;
  Mechanics out;
  const auto add_mass = [&](double mass, const Vec3& r, const Vec3& v) {
    out.P += mass * v;
    out.H += mass * r.cross(v);
    out.energy += 0.5 * mass * v.squaredNorm();
  };
  // Points with the half segment of the line end on them.
  for (const auto& p : m.points) {
    if (!p.free) continue;  // a fixed end neither moves nor counts
    const Vec3 r = x.segment<3>(p.state_offset), v = x.segment<3>(nv + p.state_offset);
    add_mass(kPointMass + kW * l / 2, r, v);
  }
  // The rod, a solid cylinder, with the half segments of the lines clamped to it.
  const auto& rod = m.rods[0];
  const Vec3 c = x.segment<3>(rod.state_offset), e = x.segment<3>(rod.state_offset + 3).normalized();
  const Vec3 vc = x.segment<3>(nv + rod.state_offset), w = x.segment<3>(nv + rod.state_offset + 3);
  const double m_rod = kRodW * kRodLen, r = kRodD / 2;
  const model::Mat3 E = e * e.transpose();
  const model::Mat3 I =
      m_rod * (r * r / 4 + kRodLen * kRodLen / 12) * (model::Mat3::Identity() - E) + m_rod * r * r / 2 * E;
  out.P += m_rod * vc;
  out.H += m_rod * c.cross(vc) + I * w;
  out.energy += 0.5 * m_rod * vc.squaredNorm() + 0.5 * w.dot(I * w);
  for (double side : {-1.0, 1.0}) {
    const Vec3 re = c + side * kRodLen / 2 * e;
    add_mass(kW * l / 2, re, vc + w.cross(re - c));
  }
  // Internal line nodes, strain and bending.
  for (size_t k = 0; k < m.lines.size(); ++k) {
    const auto& w_k = rig.sys().lines()[k];
    for (int i = 1; i < kSegs; ++i)
      add_mass(kW * l, w_k.r[static_cast<size_t>(i)], w_k.rd[static_cast<size_t>(i)]);
    std::vector<Vec3> s(kSegs);
    std::vector<double> lam(kSegs);
    for (int j = 0; j < kSegs; ++j) {
      const Vec3 dr = w_k.r[static_cast<size_t>(j + 1)] - w_k.r[static_cast<size_t>(j)];
      lam[static_cast<size_t>(j)] = dr.norm();
      s[static_cast<size_t>(j)] = dr / dr.norm();
      const double st = std::max(0.0, lam[static_cast<size_t>(j)] - l);
      out.energy += 0.5 * kEA * st * st / l;
      out.min_tension = std::min(out.min_tension, kEA * (lam[static_cast<size_t>(j)] - l) / l);
    }
    for (int i = 1; i < kSegs; ++i)
      out.energy += bending_energy(s[static_cast<size_t>(i - 1)], s[static_cast<size_t>(i)],
                                   lam[static_cast<size_t>(i - 1)] + lam[static_cast<size_t>(i)]);
    // Line 1 ends on rod end A (its node N), line 2 starts at rod end B (node 0);
    // the line continues the rod's axis there: the tangent e at both.
    if (k == 0) out.energy += bending_energy(s[kSegs - 1], e, lam[kSegs - 1]);
    if (k == 1) out.energy += bending_energy(e, s[0], lam[0]);
  }
  return out;
}

struct Drift {
  double P = 0, H = 0, E = 0;  // relative to |P0|, |H0|, E0
  double min_tension = 1e300;  // N, over the run
};

// The far ends: free 2 kg masses at 2 m from the rod, or fixed points 2.00025 m
// away, which stretch both lines by 0.0125 % (1250 N): taut throughout.
enum class Ends { Free, FixedTaut };

Drift run(Ends ends, bool rod_end_moments) {
  const bool free = ends == Ends::Free;
  const double reach = free ? kLineLen : kLineLen * 1.000125;  // m, rod end to far end
  DeckText d;
  d.line_types = {line_type("cable", 0.05, kW, kEA, 0, kEI, 0, 0, 0, 0)};
  d.rod_types = {"splice " + num(kRodD) + " " + num(kRodW) + " 0 0 0 0"};
  d.rods = {rod_row(1, "splice", "Free", {0, 0, -9.5}, {0, 0, -10.5}, 2)};
  const std::string how = free ? "Free" : "Fixed";
  d.points = {point_row(1, how, {0, 0, -9.5 + reach}, free ? kPointMass : 0, 0, 0, 0),
              point_row(2, how, {0, 0, -10.5 - reach}, free ? kPointMass : 0, 0, 0, 0)};
  d.lines = {line_row(1, "cable", "1", "R1A", kLineLen, kSegs),
             line_row(2, "cable", "R1B", "2", kLineLen, kSegs)};
  d.options = {"rk4 tScheme", "0.0001 dtM", "50 WtrDpth", "0 WtrDnsty", "0 g", "0 Currents", "0 TmaxIC"};
  Rig rig(d.str());
  EXPECT_TRUE(rig.ok()) << rig.error();
  if (!rig.ok()) return {};
  rig.model().rod_end_moments = rod_end_moments;
  const auto& m = rig.model();
  const int nv = m.n_pos;
  StateVec x = rig.sys().initial_state();
  // Straight, set moving and bending: the rod tumbling (about axes normal to
  // its own, as it can be loaded) and drifting, the free ends the other way.
  x.segment<3>(nv + m.rods[0].state_offset) = Vec3(0, -0.1, 0);
  x.segment<3>(nv + m.rods[0].state_offset + 3) = Vec3(0.3, -0.6, 0);
  if (free) {
    x.segment<3>(nv + m.points[0].state_offset) = Vec3(0.8, 0, 0);
    x.segment<3>(nv + m.points[1].state_offset) = Vec3(-0.8, 0.3, 0);
  }

  constexpr double dt = 1e-4, t_end = 2.0;  // s
  auto rk4 = stepper("rk4", dt);
  const Mechanics m0 = mechanics(rig, x);
  Drift dr;
  double bend_max = 0;
  for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
    rk4->step(rig.sys(), (k - 1) * dt, x);
    const Mechanics mk = mechanics(rig, x);
    dr.P = std::max(dr.P, (mk.P - m0.P).norm() / m0.P.norm());
    dr.H = std::max(dr.H, (mk.H - m0.H).norm() / m0.H.norm());
    dr.E = std::max(dr.E, std::abs(mk.energy - m0.energy) / m0.energy);
    dr.min_tension = std::min(dr.min_tension, mk.min_tension);
    // Rotation of the rod against the lines shows as bending at the clamps.
    const auto& w1 = rig.sys().lines()[0];
    const Vec3 s_last = (w1.r[kSegs] - w1.r[kSegs - 1]).normalized();
    const Vec3 e = x.segment<3>(m.rods[0].state_offset + 3).normalized();
    bend_max = std::max(bend_max, std::acos(std::clamp(s_last.dot(e), -1.0, 1.0)));
  }
  std::printf(
      "%s ends, rod_end_moments %d: drift of P %.2e, H %.2e, energy %.2e (relative); "
      "largest clamp angle %.2f deg; smallest tension %.1f N\n",
      free ? "free" : "fixed", rod_end_moments, dr.P, dr.H, dr.E, bend_max * 180 / std::numbers::pi,
      dr.min_tension);
  EXPECT_GT(bend_max, 0.01);  // the clamps work: more than half a degree
  return dr;
}

TEST(RodSplice, FreeSpliceConservesLinearAndAngularMomentum) {
  const Drift with = run(Ends::Free, true);
  // Every internal force pair is central or a couple whose moment reaches the
  // rod, so P and H are kept to RK4's error; measured 9e-14 and 4e-11.
  EXPECT_LT(with.P, 1e-9);
  EXPECT_LT(with.H, 1e-9);
  // MoorDyn v2.7.1 drops the clamp's moment (docs/moordyn-internals.md 3.3):
  // the rod gets the end force but not the couple, so H drifts (72 % here).
  // This also shows that the bound above can fail.
  const Drift without = run(Ends::Free, false);
  EXPECT_LT(without.P, 1e-9);  // the forces still pair up
  EXPECT_GT(without.H, 1e-2);
}

TEST(RodSplice, TautSpliceConservesEnergy) {
  // MoorDyn's bending forces are the gradient of the work integral at fixed
  // segment lengths, so the energy is kept as far as the segments keep their
  // length: what leaks is about U_bending times the strain change. Taut and
  // stiff here (1250 N against bending forces of ~40 N, EA 1e7 N), it leaks
  // 2.4e-6 of the energy, the same at dt = 1e-4 and 5e-5 s (a property of
  // the model, not of the step). Bound 2e-5. (With free ends the bending
  // forces' axial parts shorten slack segments by percents, and ~3e-3 leaks.)
  const Drift with = run(Ends::FixedTaut, true);
  EXPECT_GT(with.min_tension, 0.0);
  EXPECT_LT(with.E, 2e-5);
  // Without the end moments the clamp's couple does work on the line that the
  // rod never returns: the energy drifts by 21 % here.
  const Drift without = run(Ends::FixedTaut, false);
  EXPECT_GT(without.E, 1e-2);
}

}  // namespace
}  // namespace vivfarm::verify
