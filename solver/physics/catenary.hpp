// The elastic catenary of one line between two points, with a frictionless seabed under
// its lower end when that end rests there: the quasi-static profile a slack line starts
// on (as MoorDyn v2.7.1's Line::initialize lays it, with Jonkman's elastic catenary
// equations, FAST v7's "Catenary" routine). The same equations and the same Newton
// iteration (first guess, step damping, tolerance, restart and give-up rules), so that
// the nodes land where MoorDyn puts them; where that iteration gives up, the caller
// lays the line straight, as MoorDyn does.
#pragma once

#include <optional>
#include <vector>

namespace vivfarm::physics {

// m: a line whose ends are closer than this horizontally is laid straight (MoorDyn's rule).
inline constexpr double kCatenarySpan = 1e-4;

struct CatenaryInput {
  double XF = 0;        // m, horizontal distance from end A to end B (> 0)
  double ZF = 0;        // m, height of end B above end A (negative: B below A)
  double L = 0;         // m, unstretched length
  double EA = 0;        // N, axial stiffness
  double W = 0;         // N/m, weight in water per length (negative: buoyant)
  bool seabed = false;  // the lower end rests on a frictionless seabed the line may lie on
  double tol = 1e-5;    // -, Newton tolerance as a fraction of the fairlead tensions
};

// Horizontal (X, along A -> B) and vertical (Z, up) position of each node relative to
// end A, for the unstretched arc lengths s from end A (0 <= s <= L).
struct CatenaryProfile {
  std::vector<double> X, Z;  // m, one per entry of s
  double HF = 0, VF = 0;     // N, horizontal and vertical tension at the upper end
};

// Empty when the iteration gives up: a line too long to hang even as an "L" (flat on
// the seabed, then straight up), no convergence after two rounds, or an arc length
// outside [0, L].
std::optional<CatenaryProfile> catenary_profile(const CatenaryInput& in, const std::vector<double>& s);

}  // namespace vivfarm::physics
