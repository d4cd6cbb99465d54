#include "launch/run_summary.hpp"

#include <algorithm>
#include <exception>

#include "results/objectives.hpp"
#include "storage/study_db.hpp"

namespace vivfarm::launch {

std::optional<SelectionGap> selection_gap(const results::StudyFront& front) {
  if (!front.selected) return std::nullopt;
  SelectionGap gap;
  gap.selected = *front.selected;
  if (!front.baseline || front.archive.size() < 2) return gap;
  gap.compared = true;
  for (const results::ParetoMember& m : front.archive.members()) {
    const double norm = results::scaled_norm(m.objectives, *front.baseline);
    if (m.case_id == gap.selected) {
      gap.norm = norm;
    } else if (norm < gap.next_norm) {
      gap.next_norm = norm;
      gap.next_id = m.case_id;
    }
  }
  if (gap.norm > 0) gap.gap_percent = (gap.next_norm - gap.norm) / gap.norm * 100;  // none for J = 0
  return gap;
}

Expected<RunSummary> summarize_study(const std::string& db) {
  try {
    auto reader = storage::StudyDb::open_read_only(db);
    if (!reader) return reader.error();
    auto snapshot = reader->load_snapshot();
    if (!snapshot) return snapshot.error();
    RunSummary s;
    s.counts = storage::count_states(snapshot->cases);
    for (const storage::CaseRecord& c : snapshot->cases) {
      if (c.definition.is_baseline() && c.state == storage::CaseState::failed) s.baseline_failed = true;
      if (!c.definition.is_baseline() && c.state == storage::CaseState::done) ++s.designs_done;
      if (c.state == storage::CaseState::failed)
        s.failures.push_back({c.definition.id, c.failure_kind, c.failure_message});
    }
    s.objective_names = snapshot->definition.objective_names;
    if (snapshot->definition.robust) {
      auto robust = results::summarize_robust(*snapshot);
      if (!robust) return robust.error();
      auto study = results::RobustStudy::from_snapshot(*snapshot);
      if (!study) return study.error();
      const std::vector<std::int64_t> front = study->front();
      for (const results::DesignAggregate& a : study->designs()) {
        if (a.baseline) s.has_baseline = a.scenarios_done > 0;
        if (std::find(front.begin(), front.end(), a.design_id) == front.end()) continue;
        FrontRow row;
        row.case_id = a.design_id;
        row.selected = robust->selected && *robust->selected == a.design_id;
        row.objectives = a.objectives.value;
        const std::vector<double> reference = study->baseline_aggregate_over(a.design_id);
        for (std::size_t k = 0; k < row.objectives.size(); ++k)
          row.percent.push_back(k < reference.size()
                                    ? results::normalised_percent(row.objectives[k], reference[k])
                                    : std::numeric_limits<double>::quiet_NaN());
        s.front.push_back(std::move(row));
      }
      s.robust = std::move(*robust);
      return s;
    }
    const results::StudyFront front = results::rebuild_front(snapshot->cases, snapshot->results,
                                                             snapshot->definition.objective_names.size());
    s.has_baseline = front.baseline.has_value();
    for (results::ParetoMember& m : front.archive.members()) {
      FrontRow row;
      row.case_id = m.case_id;
      row.selected = front.selected && *front.selected == m.case_id;
      for (std::size_t k = 0; k < m.objectives.size(); ++k) {
        row.percent.push_back(front.baseline
                                  ? results::normalised_percent(m.objectives[k], (*front.baseline)[k])
                                  : std::numeric_limits<double>::quiet_NaN());
      }
      row.objectives = std::move(m.objectives);
      s.front.push_back(std::move(row));
    }
    s.selection = selection_gap(front);
    return s;
  } catch (const std::exception& e) {
    return Error{"summary of " + db + ": " + e.what()};
  }
}

}  // namespace vivfarm::launch
