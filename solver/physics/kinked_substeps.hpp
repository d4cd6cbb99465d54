// RK4 sub-steps through a force law with kinks: the BNES chords' tension has
// one at each chord's natural length. Each chord's side (stretched +1, slack -1,
// within rounding of its natural length 0) is watched; a sub-step that would
// cross a kink is cut to end on it or just past it, so that every sub-step
// integrates a smooth law. Shared by the chords' flows of sliders
// (slider_chords) and of carried points (carried_points).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace vivfarm::physics {

// The chords' flows take RK4 sub-steps at |h omega| <= this. It keeps the phase
// error per sub-step on a contact's oscillation below (h omega)^4 / 120 = 3e-5,
// and sets the energy of the bounces against the chords: a free mass rattling
// between undamped EA 1e10 N chords (about 250 bounces in 1 s) keeps its
// energy to 5e-3 at 0.25, 1.3e-1 at 0.5 and 6e-1 at 1.0 (verify_momentum_test).
inline constexpr double kChordSubstepRate = 0.25;

// More sub-steps than this in one step means chords far too stiff for their masses (a
// chord of 1e-9 m on a few kg takes millions) or a state gone non-finite: the flow gives up
// and leaves the state non-finite, which the run reports as diverged. The study decks take
// under a hundred.
inline constexpr int kMaxChordSubsteps = 100000;

// Sub-steps of a rate bound times a span: at least 1; one more than kMaxChordSubsteps for a
// bound that needs more than that, or is NaN, so that kinked_substeps gives up rather than
// take too long sub-steps (and a huge bound does not overflow the int).
inline int chord_substeps_for(double bound_times_span) {
  const double n = std::ceil(bound_times_span / kChordSubstepRate);
  if (!(n <= kMaxChordSubsteps)) return kMaxChordSubsteps + 1;
  return n < 1 ? 1 : static_cast<int>(n);
}

// A chord's side of its kink from its relative stretch (l_s - l) / l:
// stretched (+1), slack (-1), or within rounding of its natural length (0).
inline int kink_side(double stretch) { return std::abs(stretch) < 1e-14 ? 0 : (stretch > 0 ? 1 : -1); }

inline bool same_sides(const std::vector<double>& a, const std::vector<double>& b) {
  for (size_t i = 0; i < a.size(); ++i)
    if (kink_side(a[i]) != kink_side(b[i])) return false;
  return true;
}

// Advances y over tau. rk4(y, h, out) takes one sub-step, stretches(y, out)
// fills the chords' relative stretches, and next_h(y, left, h_max) gives the
// sub-step length after a chord has changed side (left: the time still to go).
// y1, ymid, g0 and g1 are work storage. Returns the sub-steps taken, or -1 when the step
// needs more than kMaxChordSubsteps (y is then NaN).
//
// A sub-step that crosses a kink is cut where the first chord reaches it: the
// root of F(h) = min over the chords that crossed of side_i * stretch_i(y(h)),
// positive before the kink and negative past it, by regula falsi with the
// Illinois modification, to within 1e-13 of the sub-step or of a stretch within
// rounding of zero. The cut sub-step ends on the kink or just past it.
template <class Y, class Rk4, class Stretches, class NextH>
int kinked_substeps(Y& y, Y& y1, Y& ymid, double tau, double h_max, Rk4&& rk4, Stretches&& stretches,
                    NextH&& next_h, std::vector<double>& g0, std::vector<double>& g1) {
  int substeps = 0;
  double left = tau;
  stretches(y, g0);
  // The chords that went from one side of their kink to the other over a sub-step,
  // each with its side at the sub-step's start.
  std::vector<std::pair<size_t, int>> crossing;
  const auto find_crossing = [&](const std::vector<double>& a, const std::vector<double>& b) {
    crossing.clear();
    for (size_t i = 0; i < a.size(); ++i) {
      const int sa = kink_side(a[i]), sb = kink_side(b[i]);
      if (sa != 0 && sb != 0 && sa != sb) crossing.emplace_back(i, sa);
    }
    return !crossing.empty();
  };
  const auto F = [&](const std::vector<double>& g) {
    double f = std::numeric_limits<double>::infinity();
    for (const auto& [i, side] : crossing) f = std::min(f, side * g[i]);
    return f;
  };
  while (left > 1e-12 * tau) {
    if (substeps >= kMaxChordSubsteps || !(h_max > 0) ||
        h_max * (kMaxChordSubsteps + 1) <= left * (1 + 1e-12)) {
      y.setConstant(std::numeric_limits<double>::quiet_NaN());
      return -1;  // gave up
    }
    double h = std::min(h_max, left);
    if (left - h < 1e-9 * tau) h = left;
    rk4(y, h, y1);
    stretches(y1, g1);
    if (find_crossing(g0, g1)) {
      double a = 0, fa = F(g0), b = h, fb = F(g1);
      int kept = 0;  // which end the last iterate replaced: -1 b, +1 a
      for (int it = 0; it < 200 && b - a > 1e-13 * h; ++it) {
        double c = (fa * b - fb * a) / (fa - fb);
        if (!(c > a && c < b)) c = 0.5 * (a + b);
        rk4(y, c, ymid);
        stretches(ymid, g1);
        const double fc = F(g1);
        if (kink_side(fc) == 0) {  // on the kink, within rounding
          b = c;
          break;
        }
        if (fc < 0) {
          b = c;
          fb = fc;
          if (kept == -1) fa *= 0.5;
          kept = -1;
        } else {
          a = c;
          fa = fc;
          if (kept == 1) fb *= 0.5;
          kept = 1;
        }
      }
      h = b;
      rk4(y, h, y1);
      stretches(y1, g1);
    }
    const bool changed = !same_sides(g0, g1);
    std::swap(y, y1);
    g0.swap(g1);
    left -= h;
    ++substeps;
    if (changed && left > 1e-12 * tau) h_max = next_h(y, left, h_max);
  }
  return substeps;
}

}  // namespace vivfarm::physics
