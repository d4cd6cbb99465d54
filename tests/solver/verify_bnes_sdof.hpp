// The BNES as the paper's SDOF (Eqs. 2-3) on a still rod, written out here
// independently of the solver: the law itself and a high-accuracy integrator.
#pragma once

#include <algorithm>
#include <cmath>

namespace vivfarm::verify {

// Two chords from the rod ends (half-length L) to the mass at offset y from
// the centre: unstretched length l0, stiffness k = EA / l0 each, damping BA on
// the chord strain rate. Tension only: no spring force while sqrt(L^2+y^2) < l0.
struct BnesSdof {
  double L = 0;   // m, half rod length
  double l0 = 0;  // m, chord unstretched length
  double EA = 0;  // N, chord axial stiffness
  double BA = 0;  // N s, chord axial damping
  double M = 0;   // kg

  double y0() const { return std::sqrt(l0 * l0 - L * L); }  // m, dead-band half-width
  double k() const { return EA / l0; }                      // N/m

  // Paper Eq. 3, with L sec(phi0) = l0: F_s = 2k (1 - l0 / sqrt(L^2 + y^2)) y
  // outside the dead band, zero inside it (N, along +y, the restoring sign
  // is applied by the caller).
  double spring(double y) const {
    const double len = std::sqrt(L * L + y * y);
    return len > l0 ? 2 * k() * (1 - l0 / len) * y : 0.0;
  }
  // Two linear axial dampers on the chord strain rate. A chord of length
  // len = sqrt(L^2 + y^2) stretches at d(len)/dt = y ydot / len; its damping
  // force BA (d len/dt) / l0 acts along the chord, whose direction has the
  // component y / len along the slider: F_d = 2 BA ydot y^2 / (l0 (L^2 + y^2)),
  // paper Eq. 3 with d_i = BA / l0. It acts slack or taut (MoorDyn's rule).
  double damping(double y, double ydot) const { return 2 * BA * ydot * y * y / (l0 * (L * L + y * y)); }

  // Paper Eq. 2 with the cable still: M yddot = -F_s - F_d.
  double accel(double y, double ydot) const { return -(spring(y) + damping(y, ydot)) / M; }

  // Energy: kinetic plus strain of the two chords (J).
  double energy(double y, double ydot) const {
    const double len = std::sqrt(L * L + y * y);
    const double stretch = len > l0 ? len - l0 : 0.0;
    return 0.5 * M * ydot * ydot + 2 * 0.5 * EA * stretch * stretch / l0;
  }
};

// One classical RK4 step of Eq. 2 on (y, ydot).
inline void rk4_step(const BnesSdof& p, double y, double v, double h, double& y1, double& v1) {
  const double k1y = v, k1v = p.accel(y, v);
  const double k2y = v + 0.5 * h * k1v, k2v = p.accel(y + 0.5 * h * k1y, k2y);
  const double k3y = v + 0.5 * h * k2v, k3v = p.accel(y + 0.5 * h * k2y, k3y);
  const double k4y = v + h * k3v, k4v = p.accel(y + h * k3y, k4y);
  y1 = y + h / 6 * (k1y + 2 * k2y + 2 * k3y + k4y);
  v1 = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
}

// Fixed-step RK4 on (y, ydot) that lands exactly on every crossing of the
// dead-band edge |y| = y0, where the force law is not smooth, so that every
// step integrates a smooth law and the global error stays O(h^4).
class BnesReference {
 public:
  BnesReference(const BnesSdof& p, double y, double ydot) : p_(p), y_(y), v_(ydot) {}

  // Advances to time t_to (s) with steps of at most h (s).
  void advance_to(double t_to, double h) {
    while (t_ < t_to - 1e-15) {
      const double step = std::min(h, t_to - t_);
      double y1, v1;
      rk4_step(p_, y_, v_, step, y1, v1);
      const double s0 = side(y_), s1 = side(y1);
      if (s0 != 0 && s1 != 0 && s0 != s1) {
        // Bisect for the sub-step that ends on the edge.
        double lo = 0, hi = step;
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (lo + hi);
          double ym, vm;
          rk4_step(p_, y_, v_, mid, ym, vm);
          (side(ym) == s0 ? lo : hi) = mid;
        }
        rk4_step(p_, y_, v_, hi, y1, v1);
        t_ += hi;
      } else {
        t_ += step;
      }
      y_ = y1;
      v_ = v1;
    }
  }
  double y() const { return y_; }
  double ydot() const { return v_; }

 private:
  // -1 inside the dead band, +1 outside; 0 within rounding of the edge.
  double side(double y) const {
    const double g = std::abs(y) - p_.y0();
    return std::abs(g) < 1e-15 ? 0.0 : (g > 0 ? 1.0 : -1.0);
  }
  BnesSdof p_;
  double t_ = 0, y_ = 0, v_ = 0;
};

}  // namespace vivfarm::verify
