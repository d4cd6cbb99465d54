// The workers a coordinator knows: their credit (cases each will accept now),
// when each was last heard, and which cases each holds. Workers with credit
// take turns (round robin), so every worker gets work before any gets more.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "coordinator/scheduling_policy.hpp"

namespace vivfarm::coordinator {

struct WorkerEntry {
  std::string name;            // as announced (host:pid)
  std::uint64_t instance = 0;  // the worker process's random id, the same on all its connections; 0: none
  int jobs = 0;                // solver threads it runs
  int credit = 0;              // cases it accepts now
  TimeMs last_heard = 0;
  std::set<std::int64_t> leases;  // cases it holds
  bool queued = false;            // in the turn queue
};

class WorkerRoster {
 public:
  // A worker announces itself (again): credit becomes `credit`; cases it
  // already holds stay with it.
  void ready(const WorkerId& id, std::string name, int jobs, int credit, TimeMs now,
             std::uint64_t instance = 0);
  bool contains(const WorkerId& id) const { return workers_.count(id) != 0; }
  const WorkerEntry* find(const WorkerId& id) const;

  void heard(const WorkerId& id, TimeMs now);
  // Every worker counts as heard `ms` later than it was: time the coordinator was not listening.
  void excuse(TimeMs ms);
  // Another connection of the same worker process (`instance` not 0), if any.
  std::optional<WorkerId> other_with_instance(const WorkerId& id, std::uint64_t instance) const;
  void add_credit(const WorkerId& id, int cases);

  // The next worker with credit, in turn; nullopt when none has any.
  std::optional<WorkerId> next_turn();
  // The worker takes one case: one credit spent.
  void spend(const WorkerId& id, std::int64_t case_id);
  void release(const WorkerId& id, std::int64_t case_id);
  // The worker holds the case without spending credit (a lease moved from another connection).
  void hold(const WorkerId& id, std::int64_t case_id);

  // Workers last heard before `cutoff`.
  std::vector<WorkerId> silent_since(TimeMs cutoff) const;
  // Forgets a worker; returns the cases it held.
  std::set<std::int64_t> remove(const WorkerId& id);

  std::size_t size() const { return workers_.size(); }
  int total_jobs() const;
  std::vector<WorkerId> ids() const;

 private:
  void enqueue(const WorkerId& id, WorkerEntry& entry);

  std::unordered_map<WorkerId, WorkerEntry> workers_;
  std::deque<WorkerId> turns_;  // may hold ids since removed; skipped lazily
};

}  // namespace vivfarm::coordinator
