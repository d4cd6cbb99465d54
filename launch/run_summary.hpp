// What a study holds once its run has ended, as plain data for a summary: how many cases
// ended how, the failures, the Pareto front against the baseline, and how far the
// selected design lies ahead of the next front member.
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "base/expected.hpp"
#include "results/robust_summary.hpp"
#include "results/study_front.hpp"
#include "storage/study_records.hpp"

namespace vivfarm::launch {

// A gap below this (percent) between the selected design and the next front member is
// within what a 1e-4 change of the current moves a BNES design's objectives (README,
// "chaotic"): one run each does not resolve the choice.
inline constexpr double kResolvedGapPercent = 10;

struct FailedCase {
  std::int64_t case_id = 0;
  std::string kind;  // "diverged", "invalid", "timeout", "worker_lost"
  std::string message;
};

struct FrontRow {
  std::int64_t case_id = 0;  // in a study with scenarios, the design's id
  bool selected = false;
  std::vector<double> objectives;  // J: |E_drag| J, |E_VIV| J, P2P1..N m
  std::vector<double> percent;     // each against the baseline's, %; NaN without a baseline
};

// The selected design against the front member nearest it, each by the norm of its J
// divided by the baseline's (results::scaled_norm, what selection minimises).
struct SelectionGap {
  std::int64_t selected = -1;
  bool compared = false;  // a baseline and a second member: the fields below are set
  double norm = 0;        // the selected design's
  std::int64_t next_id = -1;
  double next_norm = std::numeric_limits<double>::infinity();
  std::optional<double> gap_percent;  // (next_norm - norm) / norm * 100; none when norm is 0
  bool resolved() const { return !gap_percent || *gap_percent >= kResolvedGapPercent; }
};

struct RunSummary {
  storage::StateCounts counts;
  bool baseline_failed = false;
  std::int64_t designs_done = 0;
  std::vector<FailedCase> failures;              // ascending case id
  bool has_baseline = false;                     // the baseline's result is in
  std::vector<FrontRow> front;                   // ascending case id
  std::optional<SelectionGap> selection;         // a plain study's
  std::optional<results::RobustSummary> robust;  // a study with scenarios: the front rows are designs
  std::vector<std::string> objective_names;

  bool complete() const { return counts.pending + counts.leased == 0; }
  // The baseline done and at least one design: the front means something.
  bool comparable() const { return !baseline_failed && designs_done > 0; }
};

// Reads the study at `db` (read-only, beside a writer or after it).
Expected<RunSummary> summarize_study(const std::string& db);

// nullopt when the front has no selected design.
std::optional<SelectionGap> selection_gap(const results::StudyFront& front);

}  // namespace vivfarm::launch
