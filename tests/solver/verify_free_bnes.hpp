// The paper's BNES free in space (no gravity, no water): a rod, a mass on two
// chords, with or without the slider; its momenta and energy from the state
// alone, and how far a scheme lets them drift. Shared by the momentum, auto
// step and carried-point tests.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>

#include "tests/solver/verify_support.hpp"

namespace vivfarm::verify {

constexpr double kL = 0.499035, kL0 = 0.5;     // m: rod half-length, chord length
constexpr double kRodD = 0.076, kRodW = 4.73;  // m, kg/m
constexpr double kM = 4.0;                     // kg
constexpr double kEA = 1.0e6;                  // N, unless a test says otherwise
constexpr double kZc = -10.0;                  // m

struct Mechanics {
  Vec3 P = Vec3::Zero();      // kg m/s, total linear momentum
  Vec3 P_rod = Vec3::Zero();  // kg m/s, the rod's share
  Vec3 H = Vec3::Zero();      // kg m^2/s, angular momentum about the origin
  double energy = 0;          // J: kinetic + chord strain
};

// From the state alone: rod centre c, axis e, velocities v, w; the mass either
// on the slider, at p = c + s n(e) moving at v + sdot n + s ndot, or a free
// point with its own state. The rod is a solid cylinder (inertia
// m (r^2/4 + l^2/12) across, m r^2/2 along its axis; docs/model-equations.md section 2.8).
inline Mechanics mechanics(const model::Model& m, const StateVec& x, double EA = kEA) {
  const auto& rod = m.rods[0];
  const int nv = m.n_pos;
  const Vec3 c = x.segment<3>(rod.state_offset);
  const Vec3 e = x.segment<3>(rod.state_offset + 3).normalized();
  const Vec3 v = x.segment<3>(nv + rod.state_offset);
  const Vec3 w = x.segment<3>(nv + rod.state_offset + 3);
  Vec3 p, vp;
  if (!m.sliders.empty()) {
    const auto& sl = m.sliders[0];
    const double s = x[sl.state_offset], sd = x[nv + sl.state_offset];
    const Vec3 d = sl.ref_dir;
    const Vec3 u = d - d.dot(e) * e;
    const Vec3 n = u.normalized();
    const Vec3 ed = w.cross(e);
    const Vec3 ud = -d.dot(ed) * e - d.dot(e) * ed;
    const Vec3 nd = (ud - n * n.dot(ud)) / u.norm();
    p = c + s * n;
    vp = v + sd * n + s * nd;
  } else {
    p = x.segment<3>(m.points[0].state_offset);
    vp = x.segment<3>(nv + m.points[0].state_offset);
  }

  const double m_rod = kRodW * 2 * kL, r = kRodD / 2;
  const model::Mat3 E = e * e.transpose();
  const model::Mat3 I =
      m_rod * (r * r / 4 + (2 * kL) * (2 * kL) / 12) * (model::Mat3::Identity() - E) + m_rod * r * r / 2 * E;
  Mechanics out;
  out.P_rod = m_rod * v;
  out.P = out.P_rod + kM * vp;
  out.H = m_rod * c.cross(v) + I * w + kM * p.cross(vp);
  const double len_a = (p - (c - kL * e)).norm(), len_b = (p - (c + kL * e)).norm();
  const auto strain = [EA](double len) {
    const double st = std::max(0.0, len - kL0);
    return 0.5 * EA * st * st / kL0;
  };
  out.energy = 0.5 * m_rod * v.squaredNorm() + 0.5 * w.dot(I * w) + 0.5 * kM * vp.squaredNorm() +
               strain(len_a) + strain(len_b);
  return out;
}

// The BNES of the paper, free in space: a rod, the mass 0.045 m off its
// centre (outside the dead band), two chords; with or without the slider.
inline DeckText free_bnes(bool slider, double EA = kEA, double BA = 0) {
  DeckText d;
  d.line_types = {line_type("chord", 0.0001, 0, EA, BA, 0, 0, 0, 0, 0)};
  d.rod_types = {"bnesrod " + num(kRodD) + " " + num(kRodW) + " 0 0 0 0"};
  d.rods = {rod_row(1, "bnesrod", "Free", {0, 0, kZc + kL}, {0, 0, kZc - kL}, 2)};
  d.points = {point_row(1, "Free", {0, 0.045, kZc}, kM, 0, 0, 0)};
  d.lines = {line_row(1, "chord", "R1A", "1", kL0, 1), line_row(2, "chord", "R1B", "1", kL0, 1)};
  if (slider) d.sliders = {"1 1 1 y"};
  d.options = {"rk4 tScheme", "0.0001 dtM", "50 WtrDpth", "0 WtrDnsty", "0 g", "0 Currents", "0 TmaxIC"};
  return d;
}

// The largest departures from the start while `scheme` steps x at dt over t_end.
struct Drifts {
  Mechanics start;
  double P = 0;           // kg m/s, max |P - P0|
  Vec3 H = Vec3::Zero();  // kg m^2/s, max |H_i - H0_i| per component
  double H_norm = 0;      // kg m^2/s, max |H - H0|
  double energy = 0;      // J, max |E - E0|
  double rod_swing = 0;   // kg m/s, max |P_rod - P_rod0|
};

inline Drifts drifts(Rig& rig, const std::string& scheme, double dt, double t_end, StateVec& x,
                     double EA = kEA) {
  const auto& m = rig.model();
  auto st = stepper(scheme, dt);
  Drifts d;
  d.start = mechanics(m, x, EA);
  const Mechanics& m0 = d.start;
  for (int k = 1; k * dt <= t_end + 1e-12; ++k) {
    st->step(rig.sys(), (k - 1) * dt, x);
    const Mechanics mk = mechanics(m, x, EA);
    d.P = std::max(d.P, (mk.P - m0.P).norm());
    d.H = d.H.cwiseMax((mk.H - m0.H).cwiseAbs());
    d.H_norm = std::max(d.H_norm, (mk.H - m0.H).norm());
    d.energy = std::max(d.energy, std::abs(mk.energy - m0.energy));
    d.rod_swing = std::max(d.rod_swing, (mk.P_rod - m0.P_rod).norm());
  }
  return d;
}

}  // namespace vivfarm::verify
