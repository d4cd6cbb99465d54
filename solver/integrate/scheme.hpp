// The time schemes a run can step by, parsed once from their names.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace vivfarm::integrate {

enum class Scheme {
  Rk4,          // classic RK4, as MoorDyn steps it
  Rk2,          // the midpoint method, MoorDyn's RK2 (and its default)
  Heun,         // Heun's two-stage method (not MoorDyn's one-evaluation heun)
  Euler,        // forward Euler
  Rk4c,         // RK4 with the VIV mean squares as state
  Lsrk54,       // Carpenter-Kennedy's five-stage fourth-order low-storage Runge-Kutta
  Lsrk54Split,  // lsrk54 with the BNES chords sub-stepped in a flow of their own
  Lsrk54Damp,   // lsrk54 with fixed-ended lines' axial damping applied implicitly
  Auto,         // the recommended scheme and step, planned per run (auto_scheme.hpp)
};

// The scheme a name means (case-insensitive: "RK4", "rk4"), or none for a name the solver
// does not step.
std::optional<Scheme> parse_scheme(std::string_view name);
// The scheme's name as kKnownSchemes writes it.
std::string scheme_name(Scheme scheme);

// Whether simulate() knows a scheme name (parse_scheme finds it), and the names it knows, for
// messages.
bool is_known_scheme(const std::string& scheme);
inline constexpr const char* kKnownSchemes =
    "rk4, rk2, heun, euler, rk4c, lsrk54, lsrk54-split, lsrk54-damp, auto";

// Whether a scheme integrates Thorsen's mean squares as state (the continuous
// form: auto, rk4c and the lsrk54 family) rather than MoorDyn's per-step update.
bool carries_viv_memory(Scheme scheme);

}  // namespace vivfarm::integrate
