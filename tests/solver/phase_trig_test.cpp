// PhaseTrig (physics/phase_trig.hpp): the lift phases' sine and cosine by angle
// addition from a reference phase, against glibc's sin and cos.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "solver/physics/phase_trig.hpp"

namespace vivfarm::physics {
namespace {

// Phases as a run makes them: from 0 to about 300 rad (30 rad/s over 10 s), in
// increments as small as a stage's and as large as a whole step's, forwards and back.
TEST(PhaseTrig, MatchesSinAndCosWithinAFewUlp) {
  PhaseTrig trig;
  double worst = 0;
  int refreshes = 0;
  double phi = 0.3, last_ref = std::nan("");
  for (int k = 0; k < 200000; ++k) {
    phi += 0.0015 * (1.0 + std::sin(0.37 * k)) - 0.0005;  // -0.0005 .. +0.0025 rad
    double s, c;
    trig.eval(phi, s, c);
    // Reference refreshes are the only calls to sincos: the offset stays within kMaxOffset.
    if (!(std::abs(phi - last_ref) <= PhaseTrig::kMaxOffset)) {
      last_ref = phi;
      ++refreshes;
    }
    worst = std::max({worst, std::abs(s - std::sin(phi)), std::abs(c - std::cos(phi))});
  }
  const double eps = std::numeric_limits<double>::epsilon();
  std::printf("phase to %.1f rad, %d reference phases, worst error %.2e (%.1f eps)\n", phi, refreshes, worst,
              worst / eps);
  // The series are exact to 1e-20; what remains is the rounding of two products
  // and a sum of values at most 1: a few eps.
  EXPECT_LT(worst, 4 * eps);
  EXPECT_LT(refreshes, 200000 / 50);  // far fewer sincos calls than evaluations
}

// A jump past the offset limit (or the first call) takes sincos itself.
TEST(PhaseTrig, FarJumpsAreExact) {
  PhaseTrig trig;
  for (const double phi : {0.0, 1.0, -40.0, 1e4, 1e4 + 0.3, 3.0}) {
    double s, c;
    trig.eval(phi, s, c);
    EXPECT_EQ(s, std::sin(phi)) << phi;
    EXPECT_EQ(c, std::cos(phi)) << phi;
  }
}

}  // namespace
}  // namespace vivfarm::physics
