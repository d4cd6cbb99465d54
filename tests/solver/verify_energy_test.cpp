// Energy conservation of a swinging line (docs/verification.md, "Energy"):
// with no current, no damping, no drag, no seabed contact and no VIV, the
// kinetic, gravitational-buoyancy, axial strain and bending energies of the
// lumped-mass model sum to a constant.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {
namespace {

constexpr double kPi = std::numbers::pi;

// A heavy line hanging from a fixed point with a free end mass, released from
// 40 degrees off the vertical with a sideways push, so it swings in 3-D and
// bends. Ca = CaAx keeps every node's added mass isotropic: a mass matrix that
// turns with the tangent (Ca != CaAx) has no kinetic energy that MoorDyn's
// a = M^-1 F conserves, so it is left out of this test on purpose.
constexpr double kD = 0.05, kW = 20.0;    // m, kg/m
constexpr double kEA = 1.0e6, kEI = 500;  // N, N m^2
constexpr double kCa = 1.0;               // -, transverse and tangential
constexpr double kRho = 1025, kG = 9.81;  // kg/m^3, m/s^2
constexpr double kLen = 6.0;              // m
constexpr int kSegs = 12;
constexpr double kMp = 10.0, kVp = 0.002, kCap = 1.0;  // kg, m^3, -: end mass

struct EnergyParts {
  double kinetic = 0, potential = 0, strain = 0, bending = 0;  // J
  double total() const { return kinetic + potential + strain + bending; }
};

// The energies of the state, from the node positions and velocities alone
// (the line's parameters are this test's, not read back from the solver).
EnergyParts energies(Rig& rig, const StateVec& x) {
  rig.sys().kinematics(x);
  const auto& m = rig.model();
  const auto& w = rig.sys().lines()[0];
  const double l = kLen / kSegs;
  const double A = kPi / 4 * kD * kD;
  EnergyParts e;
  const Vec3 vp = x.segment<3>(m.n_pos + m.points[1].state_offset);
  for (int i = 0; i <= kSegs; ++i) {
    const double len = (i == 0 || i == kSegs) ? 0.5 * l : l;  // m
    const double mass = kW * len + kRho * A * len * kCa;      // kg, with added mass
    const Vec3 v = i == kSegs ? vp : w.rd[static_cast<size_t>(i)];
    e.kinetic += 0.5 * mass * v.squaredNorm();
    e.potential += (kW - kRho * A) * len * kG * w.r[static_cast<size_t>(i)].z();
  }
  const double z_p = x[m.points[1].state_offset + 2];
  e.kinetic += 0.5 * (kMp + kRho * kVp * kCap) * vp.squaredNorm();
  e.potential += (kMp - kRho * kVp) * kG * z_p;
  std::vector<Vec3> s(kSegs);
  std::vector<double> lam(kSegs);
  for (int j = 0; j < kSegs; ++j) {
    const Vec3 dr = w.r[static_cast<size_t>(j + 1)] - w.r[static_cast<size_t>(j)];
    lam[static_cast<size_t>(j)] = dr.norm();
    s[static_cast<size_t>(j)] = dr / dr.norm();
    const double stretch = std::max(0.0, lam[static_cast<size_t>(j)] - l);
    e.strain += 0.5 * kEA * stretch * stretch / l;
  }
  // MoorDyn's bending moment at node i is EI kappa with kappa = (4 / len) sin(theta / 2),
  // len = lambda_{i-1} + lambda_i, theta the angle between the segments; its work
  // integral is U_i = 8 EI (1 - cos(theta / 2)) / len (EI theta^2 / 2l when small).
  for (int i = 1; i < kSegs; ++i) {
    const double c = std::clamp(s[static_cast<size_t>(i - 1)].dot(s[static_cast<size_t>(i)]), -1.0, 1.0);
    const double theta = std::acos(c);
    e.bending +=
        8 * kEI * (1 - std::cos(theta / 2)) / (lam[static_cast<size_t>(i - 1)] + lam[static_cast<size_t>(i)]);
  }
  return e;
}

TEST(EnergyConservation, SwingingLineWithoutDampingKeepsItsMechanicalEnergy) {
  const double tilt = 40 * kPi / 180;
  const Vec3 top(0, 0, -5);
  const Vec3 end = top + kLen * Vec3(std::sin(tilt), 0, -std::cos(tilt));
  DeckText d;
  d.line_types = {line_type("heavy", kD, kW, kEA, 0, kEI, 0, kCa, 0, kCa)};
  d.points = {point_row(1, "Fixed", top, 0, 0, 0, 0), point_row(2, "Free", end, kMp, kVp, 0, kCap)};
  d.lines = {line_row(1, "heavy", "1", "2", kLen, kSegs)};
  d.options = {"rk4 tScheme",  "0.0002 dtM", "100 WtrDpth", num(kRho) + " WtrDnsty",
               num(kG) + " g", "0 Currents", "0 TmaxIC"};
  Rig rig(d.str());
  ASSERT_TRUE(rig.ok()) << rig.error();
  const auto& m = rig.model();
  StateVec x = rig.sys().initial_state();
  // Released straight at its unstretched length (the solver would start it on its catenary,
  // stretched to span the same ends: axial waves that are not this test's subject).
  const auto& line = m.lines[0];
  for (int i = 1; i < kSegs; ++i)
    x.segment<3>(line.state_offset + 3 * (i - 1)) = top + (end - top) * (double(i) / kSegs);
  x[m.n_pos + m.points[1].state_offset + 1] = 1.0;  // m/s sideways: a 3-D swing

  constexpr double dt = 2e-4, t_end = 4.0;  // s: about one swing period
  auto rk4 = stepper("rk4", dt);
  const EnergyParts e0 = energies(rig, x);
  double ke_max = 0, bend_max = 0, strain_max = 0, worst = 0, pe_min = e0.potential;
  for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
    rk4->step(rig.sys(), (k - 1) * dt, x);
    const EnergyParts e = energies(rig, x);
    ke_max = std::max(ke_max, e.kinetic);
    bend_max = std::max(bend_max, e.bending);
    strain_max = std::max(strain_max, e.strain);
    pe_min = std::min(pe_min, e.potential);
    worst = std::max(worst, std::abs(e.total() - e0.total()));
  }
  std::printf(
      "swing: KE max %.3f J, PE drop %.3f J, bending max %.3f J, strain max %.3f J; "
      "worst |E - E0| %.3e J (%.3e of KE max)\n",
      ke_max, e0.potential - pe_min, bend_max, strain_max, worst, worst / ke_max);
  // A real swing, with bending and stretch taking part.
  EXPECT_GT(ke_max, 100.0);
  EXPECT_GT(bend_max, 1e-3 * ke_max);
  // MoorDyn's bending force is the gradient of U_i at fixed len, so the energy
  // is kept as far as the segments keep their length: what leaks is about U_i
  // times the strain change. Measured 1.6e-5 of the kinetic energy at dt = 2e-4
  // (4.5e-5 at 4e-4, 1.1e-5 at 1e-4: RK4's error on the axial modes over a
  // floor that is that leak). Bound: 1e-4 of the swing's kinetic energy. A 1 %
  // error in the weight, buoyancy, mass or a stray damping term would exceed
  // it about 100-fold.
  EXPECT_LT(worst, 1e-4 * ke_max);
}

}  // namespace
}  // namespace vivfarm::verify
