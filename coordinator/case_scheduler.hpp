// The coordinator's decisions, as plain code over an injectable clock: who
// gets which case, what an outcome means for a case, when a worker is taken
// as lost and when a lease runs out. The coordinator's loop turns each
// decision into database events and messages; tests drive it directly.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "coordinator/case_book.hpp"
#include "coordinator/scheduling_policy.hpp"
#include "coordinator/worker_roster.hpp"

namespace vivfarm::coordinator {

struct Assignment {
  WorkerId worker;
  std::int64_t case_id = 0;
  int attempt = 0;      // 1 for the first lease of the case
  TimeMs deadline = 0;  // on the scheduler's clock
};

// A case that came back without a result, and what becomes of it.
struct CaseSetback {
  std::int64_t case_id = 0;
  FailureKind kind = FailureKind::Error;
  FailureAction action = FailureAction::Ignore;
  bool charged = true;      // false: it waited in a lost worker's prefetch, back uncharged
  std::string worker_name;  // the worker it was with
  int attempts = 0;         // leases granted so far
};

struct OutcomeDecision {
  enum class Verdict {
    Record,   // a result to commit
    Setback,  // a failure: see setback.action
    Ignore,   // late, duplicate, or an unknown case: changes nothing
  } verdict = Verdict::Ignore;
  CaseSetback setback;
  // The case was leased when the outcome came: work this coordinator handed out (an outcome
  // re-sent from before a restart finds its case pending, and is no measure of throughput).
  bool leased_here = false;
  // Not taken: the case is not final, but the peer does not hold it (or not that lease).
  bool not_held = false;
};

// Workers dropped as silent and leases taken back, found by expire().
struct Expiry {
  std::vector<WorkerId> dropped;
  std::vector<CaseSetback> setbacks;
};

class CaseScheduler {
 public:
  CaseScheduler(SchedulingPolicy policy, Clock clock);

  void add_case(std::int64_t case_id, const CaseStanding& standing);
  // Pages the study from `store` instead of being given every case (CaseBook::page_from): the
  // scheduler then holds the cases in flight and a window of `window` pending ones.
  void page_from(CaseStore& store, StoredStudy study, std::size_t window) {
    book_.page_from(store, std::move(study), window);
  }

  // --- workers ---
  // A worker announces itself. A Ready on a new connection from a worker process already
  // known on another (the same `instance`, drawn at random when the process starts: it
  // reconnected before the coordinator noticed the old connection was gone) moves the cases
  // it holds to the new connection; returns how many moved. Instance 0: not known.
  std::size_t worker_ready(const WorkerId& id, std::string name, int jobs, int credit,
                           std::uint64_t instance = 0);
  bool knows(const WorkerId& id) const { return roster_.contains(id); }
  void heard_from(const WorkerId& id);
  void add_credit(const WorkerId& id, int cases);
  // The worker began to run a case of its lease `attempt` (CaseStarted). At most as many of
  // a worker's cases count as started as it has solver threads.
  void case_started(const WorkerId& id, std::int64_t case_id, std::uint32_t attempt);

  // --- cases ---
  // Hands pending cases to workers with credit, in turn, lowest id first.
  std::vector<Assignment> assign();
  // An outcome for `case_id` from worker `from`; failure unset means success. `attempt` is
  // the lease the outcome answers. It is taken only from the worker that holds that lease
  // (CaseBook::held_by): any other is Ignore, with not_held set unless it is a late one (an
  // earlier attempt, or a failure already counted); a failure of one attempt counts once,
  // however often it is re-sent.
  OutcomeDecision on_outcome(const WorkerId& from, std::int64_t case_id, std::optional<FailureKind> failure,
                             std::uint32_t attempt);
  // Drops workers silent for longer than the peer timeout and takes back their cases: one it
  // had started is charged (WorkerLost); one still in its prefetch goes back uncharged. Then
  // takes back overdue leases (Timeout).
  Expiry expire();
  // The coordinator was not listening for `ms` (stopped, swapped out, a long commit): that
  // time does not count as any worker's silence.
  void excuse_silence(TimeMs ms) { roster_.excuse(ms); }

  // --- views ---
  const CaseCounts& counts() const { return book_.counts(); }
  bool complete() const { return book_.complete(); }
  const CaseEntry* find_case(std::int64_t case_id) const { return book_.find(case_id); }
  std::size_t cases_held() const { return book_.held(); }
  // ok, or why the store of a paged study could not be read: the caller stops serving.
  const Status& store_status() const { return book_.store_status(); }
  // Forgets the cases that became final since the last call, once their outcomes are
  // committed; returns their ids (CaseBook::release_settled).
  std::vector<std::int64_t> release_settled() { return book_.release_settled(); }
  const WorkerRoster& roster() const { return roster_; }
  std::int64_t retries() const { return retries_; }
  TimeMs now() const { return clock_(); }
  const SchedulingPolicy& policy() const { return policy_; }

 private:
  CaseSetback take_back(std::int64_t case_id, std::optional<FailureKind> charge,
                        const std::string& worker_name);

  SchedulingPolicy policy_;
  Clock clock_;
  CaseBook book_;
  WorkerRoster roster_;
  std::int64_t retries_ = 0;
};

}  // namespace vivfarm::coordinator
