// Plain data the study database holds beside the study's own definition
// (study::StudyDefinition and study::CaseDef, which it persists): what happened
// to each case. No behaviour here; StudyDb reads and writes these.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "study/study_definition.hpp"

namespace vivfarm::storage {

enum class CaseState { pending, leased, done, failed };

// "pending", "leased", "done", "failed": the spelling stored and exported.
const char* to_string(CaseState state);

// A case as it stands in the database.
struct CaseRecord {
  study::CaseDef definition;  // as created; immutable once stored
  CaseState state = CaseState::pending;
  std::string lease_worker;            // worker id holding the lease; empty unless leased
  std::int64_t lease_deadline_ms = 0;  // lease deadline, ms since the Unix epoch; 0 unless leased
  int attempts = 0;                    // leases granted so far (one lease = one attempt to run it)
  // For a failed case, why it failed. For a pending case that was requeued,
  // the last reason it came back (so a retry policy survives a resume).
  std::string failure_kind;  // "diverged", "invalid", "timeout", "worker_lost", ...
  std::string failure_message;
  double failure_t_s =
      std::numeric_limits<double>::quiet_NaN();  // s: time of divergence, NaN if not diverged
  std::string failure_worker;                    // worker that reported the failure; may be empty
};

// The paper's metrics (docs/model-equations.md section 6) of one run.
struct CaseMetrics {
  double e_viv = 0.0;       // J: VIV energy input E_VIV(t_b), signed
  double e_drag = 0.0;      // J: drag energy E_drag(t_b), signed
  std::vector<double> p2p;  // m: peak-to-peak y displacement at sensors 1..N
};

// How the solver ran.
struct SolverStats {
  std::int64_t steps = 0;  // time steps taken
  double dt_s = 0.0;       // s: time step used
  std::string scheme;      // integration scheme, e.g. "rk4"
};

// A successful run of a case, as a worker reported it.
struct CaseResult {
  std::int64_t case_id = 0;
  CaseMetrics metrics;
  SolverStats stats;
  double wall_s = 0.0;           // s: wall time of the run on the worker
  std::string worker;            // worker id that ran it
  std::int64_t recorded_ms = 0;  // ms since the Unix epoch; 0 when recording means "now"
};

// A run that ended the case for good (the retry policy is the coordinator's).
struct CaseFailure {
  std::int64_t case_id = 0;
  std::string kind;  // "diverged", "invalid", "timeout", "worker_lost"
  std::string message;
  double t_s = std::numeric_limits<double>::quiet_NaN();  // s: simulated time of divergence, NaN otherwise
  std::string worker;                                     // last worker that ran it; may be empty
};

// A lease handed to a worker: the case is leased until the deadline.
struct CaseLease {
  std::int64_t case_id = 0;
  std::string worker;
  std::int64_t deadline_ms = 0;  // ms since the Unix epoch
};

// A leased case going back to pending (worker lost, lease expired, retry after
// a first failure). kind/message, when given, are kept as the case's last reason.
struct CaseRequeue {
  std::int64_t case_id = 0;
  std::string kind;
  std::string message;
};

struct StateCounts {
  std::int64_t pending = 0;
  std::int64_t leased = 0;
  std::int64_t done = 0;
  std::int64_t failed = 0;
  std::int64_t total() const { return pending + leased + done + failed; }
  void add(CaseState state);
};

// How many of these cases are in each state.
StateCounts count_states(const std::vector<CaseRecord>& cases);

}  // namespace vivfarm::storage
