#include "worker/case_runner.hpp"

#include <chrono>
#include <exception>

#include "study/case_overrides.hpp"

namespace vivfarm::worker {

namespace {

wire::CaseOutcome run_with_solver(const CaseInput& input, const std::atomic<bool>& cancel) {
  wire::CaseOutcome outcome;
  const auto start = std::chrono::steady_clock::now();
  auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  deck::Deck deck = *input.deck;
  if (Status applied = study::apply_overrides(deck, input.overrides, input.context); !applied) {
    outcome.set_kind(wire::OUTCOME_INVALID);
    outcome.set_message(applied.error().message);
    return outcome;
  }
  run::RunSettings settings = input.settings;
  bool timed_out = false;
  settings.progress = [&](double) {
    if (cancel.load(std::memory_order_relaxed)) return false;
    if (input.wall_limit_s > 0 && elapsed_s() > input.wall_limit_s) {
      timed_out = true;
      return false;
    }
    return true;
  };
  auto run = run::simulate(deck, *input.current, settings);
  outcome.set_wall_s(elapsed_s());
  if (!run) {
    outcome.set_kind(wire::OUTCOME_INVALID);
    outcome.set_message(input.context + ": " + run.error().message);
    return outcome;
  }
  wire::SolverStats* stats = outcome.mutable_stats();
  stats->set_steps(run->steps);
  stats->set_dt(run->dt);
  stats->set_scheme(run->scheme);
  stats->set_t_reached(run->t_end);
  switch (run->status) {
    case run::RunStatus::Ok: {
      outcome.set_kind(wire::OUTCOME_OK);
      wire::Metrics* metrics = outcome.mutable_metrics();
      metrics->set_e_viv(run->E_VIV);
      metrics->set_e_drag(run->E_drag);
      for (double p2p : run->P2P) metrics->add_p2p(p2p);
      break;
    }
    case run::RunStatus::Diverged:
      outcome.set_kind(wire::OUTCOME_DIVERGED);
      outcome.set_t_diverged(run->t_diverged);
      outcome.set_message(input.context + ": diverged at t = " + std::to_string(run->t_diverged) +
                          " s: " + run->reason);
      break;
    case run::RunStatus::Cancelled:
      if (timed_out) {
        outcome.set_kind(wire::OUTCOME_TIMEOUT);
        outcome.set_message(input.context + ": stopped after the wall-time limit of " +
                            std::to_string(input.wall_limit_s) + " s at t = " + std::to_string(run->t_end) +
                            " s");
      } else {
        outcome.set_kind(wire::OUTCOME_ERROR);
        outcome.set_message(input.context + ": cancelled (worker stopping)");
      }
      break;
  }
  return outcome;
}

}  // namespace

CaseRunner solver_case_runner() {
  return [](const CaseInput& input, const std::atomic<bool>& cancel) {
    try {
      return run_with_solver(input, cancel);
    } catch (const std::exception& e) {
      // The solver reports errors as values; this keeps a surprise from
      // taking the whole worker down with it.
      wire::CaseOutcome outcome;
      outcome.set_kind(wire::OUTCOME_ERROR);
      outcome.set_message(input.context + ": " + e.what());
      return outcome;
    }
  };
}

}  // namespace vivfarm::worker
