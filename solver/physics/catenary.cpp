#include "solver/physics/catenary.hpp"

#include <algorithm>
#include <cmath>

namespace vivfarm::physics {
namespace {

// The two shapes a line takes: hanging free between its ends, or resting on the
// seabed from its lower end up to where it lifts off.
enum class Shape { Hanging, OnSeabed };

Shape shape_of(const CatenaryInput& c, double VF) {
  const double VA = VF - c.W * c.L;  // N, vertical tension at the lower end if nothing rests
  return (!c.seabed || c.W < 0 || VA > 0) ? Shape::Hanging : Shape::OnSeabed;
}

// The upper end's position error for the tensions (HF, VF), and its Jacobian.
struct Residual {
  double EX = 0, EZ = 0;                          // m, the profile's end minus the wanted end
  double dXdH = 0, dXdV = 0, dZdH = 0, dZdV = 0;  // m/N
};

Residual residual(const CatenaryInput& c, double XF, double ZF, double HF, double VF) {
  const double W = c.W, L = c.L, EA = c.EA;
  const double a = VF / HF, ra = std::sqrt(1 + a * a);
  Residual r;
  if (shape_of(c, VF) == Shape::Hanging) {
    const double b = (VF - W * L) / HF, rb = std::sqrt(1 + b * b);
    const double arc = std::asinh(a) - std::asinh(b);
    r.EX = arc * HF / W + L * HF / EA - XF;
    r.EZ = (ra - rb) * HF / W + L / EA * (VF - 0.5 * W * L) - ZF;
    r.dXdH = arc / W - (a / ra - b / rb) / W + L / EA;
    r.dXdV = (1 / ra - 1 / rb) / W;
    r.dZdH = (ra - rb) / W - (a * a / ra - b * b / rb) / W;
    r.dZdV = (a / ra - b / rb) / W + L / EA;
  } else {
    const double resting = L - VF / W;  // m of line on the seabed
    r.EX = std::asinh(a) * HF / W + L * HF / EA + resting - XF;
    r.EZ = (ra - 1) * HF / W + 0.5 * VF * VF / (W * EA) - ZF;
    r.dXdH = std::asinh(a) / W - (a / ra) / W + L / EA;
    r.dXdV = (1 / ra) / W - 1 / W;
    r.dZdH = (ra - 1 - a * a / ra) / W;
    r.dZdV = (a / ra) / W + VF / (W * EA);
  }
  return r;
}

// The first guess of the upper end's tensions, from Peyrot and Goulois's catenary parameter.
void first_guess(const CatenaryInput& c, double XF, double ZF, double& HF, double& VF) {
  const double lambda =
      c.L <= std::hypot(XF, ZF) ? 0.2 : std::sqrt(3 * ((c.L * c.L - ZF * ZF) / (XF * XF) - 1));
  HF = std::abs(0.5 * c.W * XF / lambda);
  VF = 0.5 * c.W * (ZF / std::tanh(lambda) + c.L);
}

// Newton's iteration on (HF, VF); false when it gives up.
bool solve_tensions(const CatenaryInput& c, double XF, double ZF, double& HF, double& VF) {
  const auto max_iter = static_cast<unsigned>(1.0 / c.tol);
  for (int round = 0; round < 2; ++round) {
    if (round == 1) {  // once more from the guess, with the end distances as floored
      first_guess(c, XF, ZF, HF, VF);
      HF = std::max(HF, c.tol);
    }
    for (unsigned it = 1; it <= max_iter; ++it) {
      const Residual r = residual(c, XF, ZF, HF, VF);
      const double det = r.dXdH * r.dZdV - r.dXdV * r.dZdH;
      double dH = (-r.dZdV * r.EX + r.dXdV * r.EZ) / det;
      double dV = (r.dZdH * r.EX - r.dXdH * r.EZ) / det;
      // Damped more with every iteration (to break a cycle between the shapes), and
      // HF kept positive.
      dH *= 1 - c.tol * it;
      dV *= 1 - c.tol * it;
      dH = std::max(dH, (c.tol - 1) * HF);
      if (std::abs(dH) <= std::abs(c.tol * HF) && std::abs(dV) <= std::abs(c.tol * VF)) return true;
      if (it == max_iter) break;
      HF += dH;
      VF += dV;
    }
  }
  return false;
}

}  // namespace

std::optional<CatenaryProfile> catenary_profile(const CatenaryInput& in, const std::vector<double>& s) {
  const CatenaryInput& c = in;
  if (c.W == 0 || !(c.EA > 0) || !(c.L > 0) || !(c.XF > 0)) return std::nullopt;
  // Solved with the lower end as end A; a line whose end B is the lower one is solved
  // upside down and mirrored back at the end.
  const bool reversed = c.ZF < 0;
  double XF = c.XF, ZF = reversed ? -c.ZF : c.ZF;
  if (c.W > 0 && c.seabed) {
    // Longer than the "L" (flat on the seabed, then straight up, stretched) it cannot hang.
    const double k = c.EA / c.W;
    if (c.L >= XF - k + std::sqrt(k * k + 2 * ZF * k)) return std::nullopt;
  }
  double HF = 0, VF = 0;
  first_guess(c, XF, ZF, HF, VF);  // from the distances before they are floored
  HF = std::max(HF, c.tol);
  XF = std::max(XF, c.tol);
  ZF = std::max(ZF, c.tol);
  if (!solve_tensions(c, XF, ZF, HF, VF)) return std::nullopt;

  const double W = c.W, L = c.L, EA = c.EA;
  const double VA = VF - W * L;
  const double b = VA / HF, rb = std::sqrt(1 + b * b);
  const bool hanging = shape_of(c, VF) == Shape::Hanging;
  const double resting = L - VF / W;
  CatenaryProfile p;
  p.HF = HF;
  p.VF = VF;
  const auto n = s.size();
  p.X.assign(n, 0.0);
  p.Z.assign(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (s[i] < 0 || s[i] > L) return std::nullopt;
    const double v = (VA + W * s[i]) / HF, rv = std::sqrt(1 + v * v);  // the tangent's slope at s
    const double stretch = s[i] / EA;                                  // m/N
    if (hanging) {
      p.X[i] = (std::asinh(v) - std::asinh(b)) * HF / W + stretch * HF;
      p.Z[i] = (rv - rb) * HF / W + stretch * (VA + 0.5 * W * s[i]);
    } else if (s[i] <= resting) {
      p.X[i] = s[i] + stretch * HF;
      p.Z[i] = 0;
    } else {
      p.X[i] = std::asinh(v) * HF / W + stretch * HF + resting;
      p.Z[i] = (rv - 1) * HF / W + stretch * (VA + 0.5 * W * s[i]) + 0.5 * VA * VA / (W * EA);
    }
    if (!std::isfinite(p.X[i]) || !std::isfinite(p.Z[i])) return std::nullopt;
  }
  if (reversed) {
    // Node i from end A is node n-1-i of the upside-down profile.
    std::reverse(p.X.begin(), p.X.end());
    std::reverse(p.Z.begin(), p.Z.end());
    for (std::size_t i = 0; i < n; ++i) {
      p.X[i] = XF - p.X[i];
      p.Z[i] -= ZF;
    }
  }
  return p;
}

}  // namespace vivfarm::physics
