// A study with known outcomes whose front, selected design and normalised
// metrics are worked out by hand below, for the export tests.
//
// Baseline (case 0): E_drag = -10 J, E_VIV = 20 J, P2P = 0.5, 0.4, 0.2 m,
//   so J_ref = [10, 20, 0.5, 0.4, 0.2].
// Case 1: J = [5, 10, 0.25, 0.4, 0.1]  -> dK = [-50, -50, -50, 0, -50] %;
//   ratios to J_ref [0.5, 0.5, 0.5, 1, 0.5], squared norm 2.
// Case 2: J = [2, 30, 0.5, 0.2, 0.2]   -> dK = [-80, +50, 0, -50, 0] %;
//   ratios [0.2, 1.5, 1, 0.5, 1], squared norm 4.54. Trades off with case 1.
// Case 3: J = [6, 12, 0.3, 0.5, 0.15], dominated by case 1 (<= in all five).
// Case 4: failed (diverged at 2.5 s), message with a comma and quotes.
// Case 5: still pending; case 6: leased. Neither appears in any export.
// Front = {1, 2}; selected = 1 (squared norm 2 < 4.54).
#pragma once

#include "storage/study_db.hpp"
#include "tests/storage/study_fixture.hpp"

namespace vivfarm::storage::testing {

inline const char* kFailureMessage = "NaN at node 3, \"t\" = 2.5 s";

inline Status fill_export_study(StudyDb& db) {
  CaseUpdateBatch batch;
  batch.result(sample_result(0, -10.0, 20.0, {0.5, 0.4, 0.2}));
  batch.result(sample_result(1, 5.0, -10.0, {0.25, 0.4, 0.1}));
  batch.result(sample_result(2, 2.0, 30.0, {0.5, 0.2, 0.2}));
  batch.result(sample_result(3, -6.0, 12.0, {0.3, 0.5, 0.15}));
  batch.lease({4, "worker-b", 1});
  batch.failure({4, "diverged", kFailureMessage, 2.5, "worker-b"});
  batch.lease({6, "worker-c", 1});
  auto report = db.apply(batch);
  if (!report) return report.error();
  return ok_status();
}

}  // namespace vivfarm::storage::testing
