// Plain data the study database holds: the study definition, its cases, and
// what happened to each case. No behaviour here; StudyDb reads and writes these.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

namespace vivfarm::storage {

// Everything a stateless worker needs, stored once when the study is created.
// A resumed study reads it back and never regenerates anything.
struct StudyDefinition {
  std::string spec_text;           // the study spec file as the user wrote it (TOML)
  std::string spec_name;           // where the spec came from, for messages
  std::uint64_t seed = 0;          // sampling seed the ensemble was drawn with
  std::string deck_text;           // study deck; a design case applies its overrides to it
  std::string baseline_deck_text;  // baseline deck (BNES removed), run as it is
  std::string current_text;        // current file text
  int current_kind = 1;            // MoorDyn `Currents` kind: 1 or 2
  std::string settings_json;       // JSON object: t_end, dt (or null), scheme, sensor_z[3], window [ta, tb]
  std::vector<std::string> variable_names;   // design variables, in spec order
  std::vector<std::string> objective_names;  // J, in order; empty means study::objective_names()
};

// One member of the ensemble as created. Immutable once stored.
struct CaseDefinition {
  std::int64_t id = 0;         // 0 is the baseline by convention; unique in a study
  bool is_baseline = false;    // runs baseline_deck_text (deck_ref "baseline") instead of the study deck
  std::string design_json;     // JSON object: variable name -> value (SI units of the target field)
  std::string overrides_json;  // JSON array of [path, value] pairs, applied in order to the study deck
};

enum class CaseState { pending, leased, done, failed };

// "pending", "leased", "done", "failed": the spelling stored and exported.
const char* to_string(CaseState state);

// A case as it stands in the database.
struct CaseRecord {
  CaseDefinition definition;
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
  double e_viv = 0.0;           // J: VIV energy input E_VIV(t_b), signed
  double e_drag = 0.0;          // J: drag energy E_drag(t_b), signed
  std::array<double, 3> p2p{};  // m: peak-to-peak y displacement at sensors 1..3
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
