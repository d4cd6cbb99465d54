#include "report/case_rerun.hpp"

#include "solver/current/current_reader.hpp"
#include "study/case_deck.hpp"
#include "study/settings_codec.hpp"

namespace vivfarm::report {

bool same_metrics(const run::RunResult& run, const storage::CaseMetrics& stored) {
  return run.E_VIV == stored.e_viv && run.E_drag == stored.e_drag && run.P2P == stored.p2p;
}

Expected<CaseRerun> rerun_case(const study::StudyDefinition& definition, const study::CaseDef& c,
                               const std::optional<storage::CaseResult>& stored,
                               std::function<bool(double)> progress) {
  auto deck = study::case_deck(definition, c);
  if (!deck) return deck.error();
  const study::CaseCurrent case_current = study::case_current(definition, c);
  auto current = current::read_current_text(*case_current.text, definition.current_kind, case_current.name);
  if (!current) return current.error();
  run::RunSettings settings = study::run_settings(definition.settings);
  settings.progress = std::move(progress);
  CaseRerun out;
  out.case_def = c;
  auto recorder = record_series(out.series);
  run::StepObserver* observers[] = {recorder.get()};
  auto result = run::simulate(*deck, *current, settings, observers);
  if (!result)
    return Error{"study " + definition.name + " case " + std::to_string(c.id) + ": " +
                 result.error().message};
  out.result = std::move(*result);
  out.stored = stored;
  out.matches_stored =
      stored && out.result.status == run::RunStatus::Ok && same_metrics(out.result, stored->metrics);
  return out;
}

}  // namespace vivfarm::report
