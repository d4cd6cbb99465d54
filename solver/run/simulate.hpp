// One simulation of one deck: the entry point the CLI and the workers use.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "solver/current/current_field.hpp"
#include "solver/deck/deck.hpp"
#include "solver/run/sensor_info.hpp"
#include "solver/run/step_observer.hpp"

namespace vivfarm::run {

struct RunSettings {
  double t_end = 10.0;                               // s
  std::optional<double> dt;                          // s; unset: the deck's dtM (or the scheme's own)
  std::string scheme;                                // "" : the deck's tScheme; "rk4", "auto", ...
  std::vector<double> sensor_z{-5.0, -10.0, -19.0};  // m, P2P sensing depths at t = 0
  double window_a = 0.0, window_b = 10.0;            // s, P2P window
  double viv_rms_memory = 0.05;                      // s, Thorsen running-RMS memory
  // false: drop the bending moment of clamped lines on rods, as MoorDyn v2.7.1
  // does (for comparisons with it); true: carry it (physically consistent).
  bool rod_end_moments = true;
  // true: MoorDyn v2.7.1's behaviours where vivfarm does otherwise, for comparisons with it
  // (docs/solver-model.md, "MoorDyn compatibility"): its relaxations (the stationary
  // iteration and its stopping rule; the dynamic relaxation checked every dtIC/100 with the
  // velocities kept; without dtM, the CFL step), lines on a free rod's end B laid toward
  // A + L B/|B|, free rods without velocity terms about end A, and rk4's VIV mean squares
  // stored on its stage clock. The clamped line's end moment is rod_end_moments, apart.
  bool moordyn_compat = false;
  // A sensor that cannot measure anything (metrics::sensor_problems): true, the run is refused;
  // false, it runs and the problem is a warning in the result (P2P 0 at that sensor).
  bool sensors_must_measure = true;
  // Called now and then with simulated time (s); return false to cancel.
  std::function<bool(double t)> progress;
};

enum class RunStatus { Ok, Diverged, Cancelled };
// "ok", "diverged", "cancelled": the word the CLI's JSON and the report print.
const char* to_string(RunStatus status);

struct RunResult {
  RunStatus status = RunStatus::Ok;
  double t_diverged = 0;    // s, when status == Diverged
  std::string reason;       // why it diverged / was cancelled
  double E_VIV = 0;         // J, int sum F_VIV^y v^y dt over cable nodes
  double E_drag = 0;        // J, same with Morison drag
  std::vector<double> P2P;  // m, per sensor, max-min of y over the window
  std::vector<SensorInfo> sensors;
  std::string scheme;                      // scheme actually used
  std::string scheme_detail;               // how the step was chosen (auto)
  double dt = 0;                           // s, time step actually used
  std::int64_t steps = 0;                  // accepted steps
  double t_end = 0;                        // s, simulated time reached
  double window_a = 0, window_b = 0;       // s, the P2P window applied (its end cut at t_end)
  std::vector<std::string> warnings;       // sensors that measure nothing, when allowed
  std::vector<std::string> notes;          // other warnings: the initial relaxation, the deck's scheme
  std::vector<std::string> output_errors;  // what the observers could not write (a full disk)
  double wall_s = 0;                       // s, wall time of the time loop and setup
};

// Runs the deck in the given current. Errors are bad input (unknown scheme,
// inconsistent deck, or what an observer refuses at the start); numerical blow-up is a
// RunResult with status Diverged. `observers` (the caller's: the output files of
// output/run_outputs.hpp, say) see the run's start, every dtOut of it from t = 0, and its end.
Expected<RunResult> simulate(const deck::Deck& deck, const current::CurrentField& current,
                             const RunSettings& settings, std::span<StepObserver* const> observers = {});

// Why each sensor of `settings` would measure nothing in a run of this deck (empty when all
// can), from the state the run would start from; for checking a study before its cases run.
// `notes`, if given, receives what the run would warn of its start (an initial relaxation
// that stopped short or blew up; a deck scheme that is not MoorDyn's).
Expected<std::vector<std::string>> sensor_problems(const deck::Deck& deck,
                                                   const current::CurrentField& current,
                                                   const RunSettings& settings,
                                                   std::vector<std::string>* notes = nullptr);

}  // namespace vivfarm::run
