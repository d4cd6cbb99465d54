#include "solver/run/simulate.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "solver/metrics/run_metrics.hpp"
#include "solver/model/model_builder.hpp"
#include "solver/physics/kinked_substeps.hpp"
#include "solver/run/initial_condition.hpp"
#include "solver/run/internal/seconds.hpp"
#include "solver/run/step_plan.hpp"

namespace vivfarm::run {
namespace {

// A run is diverged when the state stops being finite, a node wanders farther
// than this many water depths from the origin, or moves faster than this speed.
constexpr double kRunawayDepths = 20.0;
constexpr double kRunawaySpeed = 1.0e3;  // m/s

std::string check_state(const model::Model& m, const physics::StateVec& x) {
  if (!x.allFinite()) return "state became non-finite (NaN or Inf)";
  const double bound = kRunawayDepths * std::max(m.env.depth, 1.0);
  if (m.n_pos > 0) {
    if (x.head(m.n_pos).cwiseAbs().maxCoeff() > bound) {
      char text[64];
      std::snprintf(text, sizeof text, "runaway displacement (beyond %g m)", bound);
      return text;
    }
    if (x.segment(m.n_pos, m.n_pos).cwiseAbs().maxCoeff() > kRunawaySpeed)
      return "runaway velocity (beyond 1000 m/s)";
  }
  return {};
}

// The run's own numbers: finite, a positive span, and a P2P window that starts inside the run.
std::optional<Error> check_settings(const RunSettings& s) {
  if (!std::isfinite(s.t_end) || !(s.t_end > 0))
    return Error{"t_end must be a positive number of seconds, got " + seconds(s.t_end)};
  if (s.dt && (!std::isfinite(*s.dt) || !(*s.dt > 0)))
    return Error{"the time step must be a positive number of seconds, got " + seconds(*s.dt)};
  if (!std::isfinite(s.viv_rms_memory) || !(s.viv_rms_memory > 0))
    return Error{"the VIV RMS memory must be positive"};
  if (!std::isfinite(s.window_a) || !std::isfinite(s.window_b) || s.window_a < 0 ||
      !(s.window_a < s.window_b))
    return Error{"the P2P window must be TA,TB with 0 <= TA < TB, got " + seconds(s.window_a) + "," +
                 seconds(s.window_b)};
  if (!(s.window_a < s.t_end))
    return Error{"the P2P window starts at " + seconds(s.window_a) + " s, not before the run ends (t_end " +
                 seconds(s.t_end) + " s)"};
  for (double z : s.sensor_z)
    if (!std::isfinite(z))
      return Error{"a sensor depth must be a finite number of metres, got " + seconds(z)};
  return std::nullopt;
}

// The model a run of these settings steps (the settings checked first), and its step choice.
struct RunSetup {
  model::Model model;
  StepChoice choice;
};

Expected<RunSetup> run_setup(const deck::Deck& deck, const current::CurrentField& current,
                             const RunSettings& settings) {
  auto built = model::build_model(deck, current);
  if (!built) return built.error();
  if (auto bad = check_settings(settings)) return *bad;
  // Refused before the initial condition is relaxed (a scheme named at the deck's row).
  auto choice = choose_step(deck, settings);
  if (!choice) return choice.error();
  built->rod_end_moments = settings.rod_end_moments;
  built->moordyn_rod_b_lines = settings.moordyn_compat;
  built->moordyn_rod_inertia = settings.moordyn_compat;
  built->viv_memory_in_state = integrate::carries_viv_memory(choice->scheme);
  return RunSetup{std::move(*built), std::move(*choice)};
}

// The state a run starts from: the deck's initial condition, relaxed at the plan's step.
RelaxationReport start_state(physics::System& sys, const deck::Deck& deck, const StepChoice& choice,
                             const RunSettings& settings, physics::StateVec& x) {
  StartOptions start;
  start.deck = &deck;
  start.moordyn = settings.moordyn_compat;
  // MoorDyn relaxes with the deck's scheme; one of vivfarm's own schemes relaxes by RK4.
  start.scheme = integrate::carries_viv_memory(choice.scheme) ? integrate::Scheme::Rk4 : choice.scheme;
  return make_initial_state(sys, deck.options, choice.relaxation, settings.viv_rms_memory, x, start);
}

// A fileIC that could not be loaded (RelaxationReport::file_error), refused at its row.
Error file_ic_refused(const RelaxationReport& rep, const deck::Deck& deck) {
  return Error{deck.option_row("fileIC") + ": " + rep.file_error};
}

// A relaxation too long to run (RelaxationReport::too_long), refused at the TmaxIC row.
Error relaxation_too_long(const RelaxationReport& rep, const deck::Deck& deck) {
  return Error{deck.option_row("TmaxIC") + ": TmaxIC " + seconds(deck.options.TmaxIC) +
               " s at the relaxation's step of " + seconds(rep.dt) + " s takes more than " +
               seconds(kMaxSteps) + " steps; shorten TmaxIC (0: start from the deck's geometry at rest)"};
}

// What to tell the user when the relaxation blew up or stopped at TmaxIC short of its criterion.
std::string relaxation_warning(const RelaxationReport& rep, const deck::Options& o) {
  if (!rep.relaxed || rep.converged) return "";
  const std::string which = rep.stationary ? "the initial relaxation (ICgenDynamic 0, the static solver)"
                                           : "the initial relaxation (ICgenDynamic 1, dynamic, at dtM)";
  if (rep.diverged)
    return which + " became non-finite after " + seconds(rep.t_used) + " s at a step of " + seconds(rep.dt) +
           " s; the run starts from it and stops at once";
  if (rep.moordyn)
    return which + ", as MoorDyn v2.7.1 runs it, reached TmaxIC = " + seconds(o.TmaxIC) + " s with " +
           (rep.stationary ? "a summed acceleration of " + seconds(rep.residual) + " m/s^2, " +
                                 seconds(rep.residual / rep.initial_residual) + " of the start's"
                           : std::string("the fairlead tensions still changing")) +
           ", short of threshIC = " + seconds(o.threshIC) + "; the run starts from the state reached";
  if (rep.stationary)
    return which + " reached TmaxIC = " + seconds(o.TmaxIC) + " s with an RMS acceleration at rest of " +
           seconds(rep.residual) + " m/s^2, " + seconds(rep.residual / rep.initial_residual) +
           " of the start's, short of threshIC = " + seconds(o.threshIC) +
           "; the run starts from the shape reached (raise TmaxIC, or check that the deck has a static "
           "equilibrium: a slack line hanging straight has none)";
  return which + " reached TmaxIC = " + seconds(o.TmaxIC) +
         " s before the line-end tensions settled to threshIC; the run starts from the shape reached, at "
         "rest "
         "(raise TmaxIC or CdScaleIC, or use ICgenDynamic 0)";
}

// What a run warns of its start: its step choice's notes, then the relaxation's.
std::vector<std::string> start_notes(const RelaxationReport& relaxation, const deck::Deck& deck,
                                     const StepChoice& choice) {
  std::vector<std::string> notes = choice.notes;
  if (std::string note = relaxation_warning(relaxation, deck.options); !note.empty())
    notes.push_back(std::move(note));
  return notes;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::Ok:
      return "ok";
    case RunStatus::Diverged:
      return "diverged";
    case RunStatus::Cancelled:
      return "cancelled";
  }
  return "unknown";
}

Expected<std::vector<std::string>> sensor_problems(const deck::Deck& deck,
                                                   const current::CurrentField& current,
                                                   const RunSettings& settings,
                                                   std::vector<std::string>* notes) {
  auto setup = run_setup(deck, current, settings);
  if (!setup) return setup.error();
  physics::System sys(setup->model);
  physics::StateVec x;
  const RelaxationReport relaxation = start_state(sys, deck, setup->choice, settings, x);
  if (!relaxation.file_error.empty()) return file_ic_refused(relaxation, deck);
  if (relaxation.too_long) return relaxation_too_long(relaxation, deck);
  if (notes != nullptr) *notes = start_notes(relaxation, deck, setup->choice);
  if (!x.allFinite()) return std::vector<std::string>{};  // a relaxation that blew up: the run reports it
  if (auto steps = plan_steps(setup->choice, sys, x, deck, settings); !steps) return steps.error();
  sys.kinematics(x);
  return metrics::sensor_problems(sys, metrics::find_sensors(sys, settings.sensor_z));
}

Expected<RunResult> simulate(const deck::Deck& deck, const current::CurrentField& current,
                             const RunSettings& settings, std::span<StepObserver* const> observers) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto setup = run_setup(deck, current, settings);
  if (!setup) return setup.error();
  const model::Model& m = setup->model;
  const StepChoice& choice = setup->choice;

  physics::System sys(m);
  physics::StateVec x;
  const RelaxationReport relaxation = start_state(sys, deck, choice, settings, x);
  if (!relaxation.file_error.empty()) return file_ic_refused(relaxation, deck);
  if (relaxation.too_long) return relaxation_too_long(relaxation, deck);
  auto planned = plan_steps(choice, sys, x, deck, settings);
  if (!planned) return planned.error();
  std::unique_ptr<integrate::Stepper> stepper = std::move(planned->stepper);
  const double dt = planned->dt;
  const double rms_memory = settings.viv_rms_memory;
  const std::int64_t n_steps = planned->steps;
  sys.kinematics(x);

  RunResult res;
  // rk4c is RK4's stepper on the continuous VIV memory: a different model form, named apart.
  res.scheme = choice.scheme == integrate::Scheme::Rk4c ? "rk4c" : stepper->name();
  res.scheme_detail = planned->auto_plan.empty() ? stepper->name() : planned->auto_plan;
  res.dt = dt;
  auto sensors = metrics::find_sensors(sys, settings.sensor_z);
  res.warnings = metrics::sensor_problems(sys, sensors);
  res.notes = start_notes(relaxation, deck, choice);
  if (settings.sensors_must_measure && !res.warnings.empty()) return Error{res.warnings.front()};
  for (const auto& s : sensors) {
    SensorInfo info;
    info.z_target = s.z_target;
    info.line_id = s.line >= 0 ? m.lines[static_cast<size_t>(s.line)].deck_id : 0;
    info.node = s.node;
    info.z0 = s.z0;
    res.sensors.push_back(info);
  }
  metrics::RunMetrics run_metrics(sensors, settings.window_a, settings.window_b);

  for (StepObserver* o : observers)
    if (Status started = o->on_start(RunStart{deck, m, res.sensors}, res.notes); !started)
      return started.error();
  const double dt_out = deck.options.dtOut > 0 ? deck.options.dtOut : dt;
  const auto out_every = std::max<std::int64_t>(1, std::llround(dt_out / dt));

  const auto progress_every = std::max<std::int64_t>(1, n_steps / 100);
  double t = 0;
  physics::StateVec dx, x_start;
  if (!observers.empty()) {
    // A first row at t = 0 (MoorDyn's files start one dtOut later; docs/outputs.md).
    physics::EvalOptions eo;
    eo.rms_weight = std::min(1.0, dt / rms_memory);
    eo.rms_memory = rms_memory;
    sys.derivative(0.0, x, dx, eo);
    for (StepObserver* o : observers) o->on_sample(0.0, sys, x, run_metrics);
  }
  // One step of length h from t_from to t_to (the stepper's own, or a remainder step of
  // MoorDyn's clock), its output row if row_at >= 0, then the checks; false when the run ends
  // there (diverged or cancelled).
  std::int64_t k = 0;  // steps taken
  const auto advance = [&](double t_from, double h, double t_to, double row_at) {
    x_start = x;
    if (h == dt)
      stepper->step(sys, t_from, x);
    else
      stepper->step_by(sys, t_from, x, h);
    // The sample of time t_from: the power of the step's first evaluation at (t_from, x_k)
    // and the sensors' y at x_k.
    sys.kinematics(x_start);
    run_metrics.sample(t_from, stepper->start_power(), sys);
    t = t_to;
    if (row_at >= 0 && !observers.empty()) {
      // Output rows as MoorDyn writes them: the accepted state at t, the loads of the step's
      // last stage.
      sys.kinematics(x);
      for (StepObserver* o : observers) o->on_sample(row_at, sys, x, run_metrics);
    }
    std::string why = check_state(m, x);
    if (!why.empty() && sys.chord_substeps_ran_out())
      why =
          "the BNES chords needed more than " + std::to_string(physics::kMaxChordSubsteps) +
          " sub-steps in one step (a chord far too stiff or too short for the masses it holds) and the state "
          "became non-finite";
    if (!why.empty()) {
      res.status = RunStatus::Diverged;
      res.t_diverged = t;
      res.reason = why;
      return false;
    }
    if (settings.progress && k % progress_every == 0 && !settings.progress(t)) {
      res.status = RunStatus::Cancelled;
      res.reason = "cancelled";
      return false;
    }
    ++k;
    return true;
  };
  const bool moordyn_clock = settings.moordyn_compat && stepper->steps_by() && deck.options.dtOut > 0;
  if (!moordyn_clock) {
    for (bool going = true; going && k < n_steps;) {
      const double t_to = static_cast<double>(k + 1) * dt;
      going = advance(t, dt, t_to, (k + 1) % out_every == 0 && k + 1 < n_steps ? t_to : -1.0);
    }
  } else {
    // The steps MoorDyn's C API takes when it is stepped to each output time t_j = j dtOut, as
    // MoorDyn's own runs of its test decks were made (MoorDyn::Step): from its clock t, steps
    // of dtM while what is left of t_j - t is more than dtM, then one of what is left (often a
    // rounding residue of 1e-18 s, whose last stage gives the row's loads), the clock growing
    // as its scheme adds it up (h/2 twice a step for rk2 and rk4).
    const bool halves = res.scheme == "rk4" || res.scheme == "rk2";
    const auto n_rows = static_cast<std::int64_t>(std::floor(settings.t_end / dt_out * (1 + 1e-12)));
    // A last, shorter interval to t_end when t_end is not a whole number of dtOut.
    const bool tail = settings.t_end - static_cast<double>(n_rows) * dt_out > 1e-9 * dt_out;
    bool going = true;
    for (std::int64_t j = 1; j <= n_rows + (tail ? 1 : 0) && going; ++j) {
      const double t_row = j <= n_rows ? static_cast<double>(j) * dt_out : settings.t_end;
      double left = t_row - t, h;
      while ((h = left) > 0 && going) {
        h = std::min(h, dt);
        left -= h;
        going = advance(t, h, halves ? t + 0.5 * h + 0.5 * h : t + h, left > 0 ? -1.0 : t_row);
      }
    }
  }
  if (res.status == RunStatus::Ok) {
    // Final sample at t_end from one more evaluation (it also feeds the outputs).
    physics::EvalOptions eo;
    eo.rms_weight = std::min(1.0, dt / rms_memory);
    eo.rms_memory = rms_memory;
    sys.derivative(t, x, dx, eo);
    run_metrics.sample(t, sys.cable_power(), sys);
    if (!moordyn_clock)  // (on MoorDyn's clock the last row is written)
      for (StepObserver* o : observers) o->on_sample(t, sys, x, run_metrics);
  }
  for (StepObserver* o : observers)
    for (std::string& error : o->finish()) res.output_errors.push_back(std::move(error));
  res.steps = static_cast<std::int64_t>(std::llround(t / dt));
  // The steps end at t_end to rounding; report the time asked for when the run got there.
  res.t_end = res.status == RunStatus::Ok ? settings.t_end : t;
  res.window_a = settings.window_a;
  res.window_b =
      std::max(res.window_a, std::min(settings.window_b, res.t_end));  // empty if the run stopped first
  res.E_VIV = run_metrics.E_VIV();
  res.E_drag = run_metrics.E_drag();
  res.P2P = run_metrics.P2P();
  res.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace vivfarm::run
