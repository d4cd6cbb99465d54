// `--scheme auto`: the project's recommended scheme and step for 1 % accuracy.
//
// The scheme: Carpenter-Kennedy's five-stage fourth-order low-storage
// Runge-Kutta (lsrk54) over the whole state, with Thorsen's running mean
// squares integrated as state (d ms/dt = (y^2 - ms)/T_rms, using the same
// evaluation's acceleration), so the VIV model is a smooth ODE and the run
// converges at fourth order in dt. MoorDyn's once-per-step update of the mean
// squares with the previous evaluation's acceleration is first order in dt.
//
// The step: a fixed fraction of the scheme's real stability limit,
// 4.66 / rho(J), where the spectral radius rho of the Jacobian at t = 0 is found
// by power iteration on finite-difference Jacobian-vector products. The cable's
// largest eigenvalues are real (the axial damping of its shortest modes), which
// is where lsrk54 reaches 0.93 per evaluation and RK4 0.70. With BNES on
// sliders, auto is lsrk54-split: the slider chords' hardening contact (up to
// ~1e4 rad/s) is sub-stepped in a flow of its own (physics/slider_chords.hpp),
// and the step is the rest's. So it is for BNES masses hung without a slider
// on chords from a free rod (MoorDyn's model) when their chords are stiff
// enough to matter (kCarrySplitRatio): the mass rides on its rod in the
// cable's step and moves against it in the chords' flow
// (physics/carried_points.hpp). Otherwise taut stiff chords set the step
// (their bound, physics/chord_points.hpp).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "solver/integrate/stepper.hpp"
#include "solver/model/model.hpp"
#include "solver/physics/system.hpp"

namespace vivfarm::integrate {

// Without BNES, auto splits the axial damping off (lsrk54-damp) when that
// lengthens the step by at least this factor: a step of the split costs 1.20
// of lsrk54's (instructions per step on the example bare cable, callgrind).
inline constexpr double kDampSplitGain = 1.3;
// Fraction of the RK4 stability limit used (docs/solver-model.md: how it was chosen).
inline constexpr double kAutoStabilityFraction = 0.8;
// lsrk54-damp when every line is split: the fraction of lsrk54's imaginary
// limit over hypot(rho(J) of the rest, the axial bound), a bound rather than an
// estimate. On the example bare cable the split holds its results to 0.03 % up
// to 7.7e-4 s, loses 2 % of E_drag at 8.5e-4 s and diverges at 1.1e-3 s; 0.9 is 6.8e-4 s.
inline constexpr double kDampBoundFraction = 0.9;
// With BNES masses, the fraction of the cable's stable step taken (measured).
inline constexpr double kBnesStepFraction = 0.6;
// Stability boundaries on the negative real axis, |h lambda|: RK4, and lsrk54
// (the auto scheme), found from each scheme's stability polynomial.
inline constexpr double kRk4RealStabilityLimit = 2.785;
inline constexpr double kLsrk54RealStabilityLimit = 4.6567;
// lsrk54's boundary on the imaginary axis (undamped oscillations), |h omega|.
inline constexpr double kLsrk54ImagStabilityLimit = 3.3407;
// Without sliders, auto carries BNES masses on chords in the split when the
// chords would cut lsrk54's step below this fraction of the split's: below it
// the split's chord sub-steps cost less than the shorter steps (measured on the
// example deck without sliders, 2 s of P1, alternated runs: EA 1e8 N, chords'
// step 0.74 of the split's: the split 22 % slower; EA 1e9, 0.23: 1.9 times
// faster; EA 1e10, 0.074: 3.5 times faster).
inline constexpr double kCarrySplitRatio = 0.5;

struct AutoPlan {
  double dt = 0;               // s, the step
  double spectral_radius = 0;  // 1/s, rho(J) estimate at t = 0
  double chord_rate = 0;       // 1/s, bound on the modes of BNES points on chords (0: none)
  bool bnes = false;           // BNES masses present (sliders or chord points)
  bool split = false;          // sliders or carried points: lsrk54-split, the chords in a flow of their own
  bool damp = false;           // no BNES: lsrk54-damp, the lines' axial damping applied implicitly
  double axial_bound = 0;      // 1/s, with damp: the taut lines' elastic axial modes
};

// Estimates rho(J) at (0, x0); an explicit dt overrides the choice of step.
AutoPlan plan_auto_scheme(physics::System& sys, const physics::StateVec& x0, std::optional<double> dt,
                          double rms_memory);
std::unique_ptr<Stepper> make_auto_stepper(StepSettings s, const AutoPlan& plan);
// What the plan chose, for logs and --json (call again after changing dt).
std::string describe_auto_plan(const AutoPlan& plan);

// Power iteration for the largest |eigenvalue| of d f / d x at (t, x), 1/s.
// `direction`, if given, receives the mean cosine between each iterate and its
// image: near -1 when the largest eigenvalues are negative real (damped), near 0
// when they are an imaginary pair (undamped oscillation), cos(arg lambda) between.
double estimate_spectral_radius(physics::System& sys, double t, const physics::StateVec& x,
                                const physics::EvalOptions& opt, int iterations = 200,
                                double* direction = nullptr);
// The most of lsrk54's stability radius along the direction of the largest
// eigenvalues that auto's step takes (the real-axis rule, kAutoStabilityFraction,
// is the smaller on the study decks: 0.8 x 4.6567 against 0.9 x 4.34 at 165 deg).
inline constexpr double kDirectionMargin = 0.9;
// Largest eigenvalues this far from the negative real axis (mean cosine above minus
// this) are taken as oscillatory, and the lines' axial-mode bound joins rho(J). The
// study decks' are at -0.96 to -0.97; an undamped chain's at 0.00.
inline constexpr double kOscillatoryDirection = 0.8;

}  // namespace vivfarm::integrate
