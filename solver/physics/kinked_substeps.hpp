// RK4 sub-steps through a force law with kinks: the BNES chords' tension has
// one at each chord's natural length. Each chord's side (stretched +1, slack -1,
// within rounding of its natural length 0) is watched; a sub-step that would
// cross a kink is cut by bisection to end just past it, so that every sub-step
// integrates a smooth law. Shared by the chords' flows of sliders
// (slider_chords) and of carried points (carried_points).
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

namespace vivfarm::physics {

// The chords' flows take RK4 sub-steps at |h omega| <= this. It keeps the phase
// error per sub-step on a contact's oscillation below (h omega)^4 / 120 = 3e-5,
// and sets the energy of the bounces against the chords: a free mass rattling
// between undamped EA 1e10 N chords (about 250 bounces in 1 s) keeps its
// energy to 5e-3 at 0.25, 1.3e-1 at 0.5 and 6e-1 at 1.0 (verify_momentum_test).
inline constexpr double kChordSubstepRate = 0.25;

// A chord's side of its kink from its stretch gap = l_s - l: stretched (+1),
// slack (-1), or within rounding of its natural length l (0).
inline int kink_side(double gap, double l) { return std::abs(gap) < 1e-14 * l ? 0 : (gap > 0 ? 1 : -1); }

inline bool crossed_kink(const std::vector<int>& a, const std::vector<int>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != 0 && b[i] != 0 && a[i] != b[i]) return true;
  return false;
}

// Advances y over tau. rk4(y, h, out) takes one sub-step, sides(y, out) fills
// the chords' sides, and next_h(y, left, h_max) gives the sub-step length after
// a chord has changed side (left: the time still to go). y1, ymid, side0 and
// side1 are work storage. Returns the sub-steps taken.
template <class Y, class Rk4, class Sides, class NextH>
int kinked_substeps(Y& y, Y& y1, Y& ymid, double tau, double h_max, Rk4&& rk4, Sides&& sides, NextH&& next_h,
                    std::vector<int>& side0, std::vector<int>& side1) {
  int substeps = 0;
  double left = tau;
  sides(y, side0);
  while (left > 1e-12 * tau) {
    double h = std::min(h_max, left);
    if (left - h < 1e-9 * tau) h = left;
    rk4(y, h, y1);
    sides(y1, side1);
    if (crossed_kink(side0, side1)) {
      // Bisect for the sub-step that ends just past the first kink.
      double lo = 0, hi = h;
      for (int it = 0; it < 50; ++it) {
        const double mid = 0.5 * (lo + hi);
        rk4(y, mid, ymid);
        sides(ymid, side1);
        (crossed_kink(side0, side1) ? hi : lo) = mid;
      }
      h = hi;
      rk4(y, h, y1);
      sides(y1, side1);
    }
    const bool changed = side0 != side1;
    std::swap(y, y1);
    side0.swap(side1);
    left -= h;
    ++substeps;
    if (changed && left > 1e-12 * tau) h_max = next_h(y, left, h_max);
  }
  return substeps;
}

}  // namespace vivfarm::physics
