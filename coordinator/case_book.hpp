// Where every case of a study stands, as far as the coordinator decides:
// pending (in id order, so the baseline, id 0, goes first and a requeued case
// goes before fresher ones), leased to one worker until a deadline, or final
// (done / failed). The retry rules live here; no sockets, no database.
//
// A book holds every case it is given (add), or, paging a study from a CaseStore (page_from),
// only the cases in flight: the leased ones, the requeued ones and a window of pending ones,
// paged in from the store in id order as the window drains. Of the others it keeps how many
// stand where and which are final (a bit a case); what it is asked of a pending case it does
// not hold yet, it asks the store.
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

#include "base/expected.hpp"
#include "coordinator/case_id_set.hpp"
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

// A case as a CaseStore holds it.
struct StoredCase {
  std::int64_t case_id = 0;
  CaseStanding standing;
};

// What a book paging a study is told of it when it opens, before the stored leases are voided.
struct StoredStudy {
  CaseCounts counts;               // every case; a stored lease counts as pending
  CaseIdSet settled;               // the done and failed cases
  std::vector<StoredCase> leased;  // the cases stored leased: held from the start (held_by)
};

// Where a paging book finds the cases it does not hold (the coordinator's: StoredCases, the
// study database). Called from the book's thread only.
class CaseStore {
 public:
  virtual ~CaseStore() = default;
  // Up to `limit` cases stored pending with an id above `after`, ascending id.
  virtual Expected<std::vector<StoredCase>> pending_after(std::int64_t after, std::size_t limit) = 0;
  // How the case stands in the store; nullopt when there is no such case.
  virtual Expected<std::optional<CaseStanding>> standing(std::int64_t case_id) = 0;
};

class CaseBook {
 public:
  explicit CaseBook(SchedulingPolicy policy) : policy_(policy) {}

  // A case the book holds from now on, counted where it stands.
  void add(std::int64_t case_id, const CaseStanding& standing);

  // Pages the study `store` holds instead of holding all of it: the book takes `study`'s
  // counts and final cases, holds its stored leases, and pages pending cases in `window` at a
  // time (in id order, above the last it paged) whenever it holds none. On an empty book; the
  // store outlives the book. A store's error stops the paging; store_status() says it.
  void page_from(CaseStore& store, StoredStudy study, std::size_t window);

  // The case as held; nullptr when the book does not hold it (final and released, pending and
  // not paged in yet, or no such case).
  const CaseEntry* find(std::int64_t case_id) const;
  // A case the book does not hold, as the store has it (a stored lease read as pending, as
  // add reads it); nullopt when it is not in the store, or without a store.
  std::optional<CaseEntry> stored_entry(std::int64_t case_id);
  // The pending case to lease next, lowest id first; pages the next window in when the book
  // holds no pending case and the store has some.
  std::optional<std::int64_t> next_pending();
  // Whether the case is final: done or failed, held or not.
  bool settled(std::int64_t case_id) const { return settled_.contains(case_id); }
  // Stops holding the cases that became final since the last call (their outcomes are
  // committed: the caller says so by calling); returns their ids. A later outcome for one
  // of them is known final by settled().
  std::vector<std::int64_t> release_settled();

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
  // How many cases the book holds: with a store, the ones in flight.
  std::size_t held() const { return cases_.size(); }
  // ok, or why the store could not be read (the book pages no more after it).
  const Status& store_status() const { return store_status_; }

 private:
  void hold(std::int64_t case_id, const CaseStanding& standing, bool counted);
  void page_in();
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
  CaseIdSet settled_;                        // every final case, held or not
  std::vector<std::int64_t> newly_settled_;  // final since the last release_settled

  // Paging (page_from): every case stored pending with an id up to paged_through_ is held.
  CaseStore* store_ = nullptr;
  std::size_t window_ = 0;
  std::int64_t paged_through_ = 0;
  bool drained_ = false;  // the store had no pending case above paged_through_
  Status store_status_ = ok_status();
};

}  // namespace vivfarm::coordinator
