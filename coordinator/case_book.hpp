// Where every case of a study stands, as far as the coordinator decides:
// pending (in id order, so the baseline, id 0, goes first and a requeued case
// goes before fresher ones), leased to one worker until a deadline, or final
// (done / failed). The retry rules live here; no sockets, no database.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "coordinator/scheduling_policy.hpp"

namespace vivfarm::coordinator {

enum class CaseStage { Pending, Leased, Done, Failed };

// What the database says about a case when the study is loaded. A lease in
// the database does not survive the coordinator that granted it: load a
// leased case as Pending.
struct CaseStanding {
  CaseStage stage = CaseStage::Pending;
  int attempts = 0;                         // leases granted so far, every session
  std::optional<FailureKind> last_failure;  // why it last came back, if it did
  std::string lease_worker;                 // Leased: the worker name its lease was stored with
};

struct CaseEntry {
  CaseStage stage = CaseStage::Pending;
  int attempts = 0;
  std::array<int, 5> failures{};  // per FailureKind; seeded with the stored last reason
  std::optional<FailureKind> last_failure;
  WorkerId holder;                             // when Leased
  TimeMs deadline = 0;                         // when Leased
  std::vector<std::uint32_t> failed_attempts;  // attempts whose failure was counted
  bool started = false;                        // when Leased: its worker has begun to run it
};

// What to do with a case after a failure or a lost lease.
enum class FailureAction {
  Requeue,  // back to pending, to be run again
  Fail,     // recorded failed for good
  Counted,  // counted against the case; another worker still holds it
  Ignore,   // the case is already final (late, duplicate) or unknown
};

struct CaseCounts {
  std::int64_t pending = 0, leased = 0, done = 0, failed = 0;
  std::int64_t total() const { return pending + leased + done + failed; }
};

class CaseBook {
 public:
  explicit CaseBook(SchedulingPolicy policy) : policy_(policy) {}

  void add(std::int64_t case_id, const CaseStanding& standing);

  const CaseEntry* find(std::int64_t case_id) const;
  std::optional<std::int64_t> next_pending() const;

  // Whether an outcome of `attempt` for the case comes from its lease holder: the worker `id`
  // holds the case's current lease, `attempt`; or the case's last lease, `attempt`, ended
  // without an outcome (voided by a restart, its worker dropped as silent, run out) while
  // held by a worker of that `name`, and no one has been given the case since.
  bool held_by(std::int64_t case_id, const WorkerId& id, const std::string& name,
               std::uint32_t attempt) const;

  // Pending -> Leased. Returns the attempt number (1 for the first lease).
  int lease(std::int64_t case_id, const WorkerId& worker, TimeMs deadline);

  // A successful outcome: true when it is to be recorded (the case was not
  // final). Any lease on it ends.
  bool finish(std::int64_t case_id);

  // A failure reported for the case by `worker`. A second report of the same `attempt` (a
  // worker re-sending an outcome it had no acknowledgement for) is ignored. The case fails
  // when it has failed the same way too often, or been charged attempt_limit times in all.
  FailureAction fail(std::int64_t case_id, FailureKind kind, const WorkerId& worker, std::uint32_t attempt);

  // The coordinator takes back the lease of the case, held by a worker called `name`: charged
  // as `kind` (its worker fell silent while running it, or the lease ran out), or uncharged
  // (it waited in the prefetch of a worker that is gone). Requeue or Fail; Ignore when the
  // case is not leased. Either way that worker may still report this lease (held_by).
  FailureAction take_back(std::int64_t case_id, std::optional<FailureKind> charge, const std::string& name);

  // The holder of the case's lease `attempt` has begun to run it (CaseStarted).
  void mark_started(std::int64_t case_id, const WorkerId& worker, std::uint32_t attempt);

  // The lease `from` holds on the case passes to `to` (the same worker on a new connection).
  void transfer(std::int64_t case_id, const WorkerId& from, const WorkerId& to);

  // Leased cases whose deadline is at or before `now`, ascending deadline.
  std::vector<std::int64_t> overdue(TimeMs now) const;

  const CaseCounts& counts() const { return counts_; }
  bool complete() const { return counts_.pending == 0 && counts_.leased == 0; }

 private:
  void set_stage(CaseEntry& entry, std::int64_t case_id, CaseStage stage);
  bool exhausted(const CaseEntry& entry, FailureKind kind) const;

  // A lease that ended without an outcome; its worker may still report it.
  struct EndedLease {
    std::string worker;  // its name
    int attempt = 0;
  };

  SchedulingPolicy policy_;
  std::unordered_map<std::int64_t, CaseEntry> cases_;
  std::unordered_map<std::int64_t, EndedLease> ended_;  // pending cases' last leases, by case
  std::set<std::int64_t> pending_;
  std::set<std::pair<TimeMs, std::int64_t>> deadlines_;  // (deadline, case id) of leased cases
  CaseCounts counts_;
};

}  // namespace vivfarm::coordinator
