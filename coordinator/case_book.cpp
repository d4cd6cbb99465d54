#include "coordinator/case_book.hpp"

#include <algorithm>

namespace vivfarm::coordinator {

namespace {
std::size_t slot(FailureKind kind) { return static_cast<std::size_t>(kind); }

std::int64_t& counter(CaseCounts& counts, CaseStage stage) {
  switch (stage) {
    case CaseStage::Pending:
      return counts.pending;
    case CaseStage::Leased:
      return counts.leased;
    case CaseStage::Done:
      return counts.done;
    case CaseStage::Failed:
      return counts.failed;
  }
  return counts.pending;
}
}  // namespace

void CaseBook::add(std::int64_t case_id, const CaseStanding& standing) {
  CaseEntry entry;
  // A stored lease belonged to a coordinator that is gone.
  entry.stage = standing.stage == CaseStage::Leased ? CaseStage::Pending : standing.stage;
  entry.attempts = standing.attempts;
  entry.last_failure = standing.last_failure;
  if (standing.last_failure) entry.failures[slot(*standing.last_failure)] = 1;
  // Stored pending after `attempts` leases: the last lease's outcome was committed (a lease
  // is stored as leased, and only a setback makes it pending again; the coordinator reads the
  // stages before it voids stored leases). A worker re-sending that failure to a restarted
  // coordinator is then not counted a second time.
  if (standing.stage == CaseStage::Pending && standing.attempts > 0 && standing.last_failure)
    entry.failed_attempts.push_back(static_cast<std::uint32_t>(standing.attempts));
  // The worker of a voided lease may still report it (it re-sends its outbox to a restarted
  // coordinator): its outcome counts until the case is leased again.
  if (standing.stage == CaseStage::Leased && !standing.lease_worker.empty() && standing.attempts > 0)
    ended_[case_id] = {standing.lease_worker, standing.attempts};
  auto [it, inserted] = cases_.insert_or_assign(case_id, entry);
  (void)it;
  (void)inserted;
  ++counter(counts_, entry.stage);
  if (entry.stage == CaseStage::Pending) pending_.insert(case_id);
}

const CaseEntry* CaseBook::find(std::int64_t case_id) const {
  auto it = cases_.find(case_id);
  return it == cases_.end() ? nullptr : &it->second;
}

std::optional<std::int64_t> CaseBook::next_pending() const {
  if (pending_.empty()) return std::nullopt;
  return *pending_.begin();
}

bool CaseBook::held_by(std::int64_t case_id, const WorkerId& id, const std::string& name,
                       std::uint32_t attempt) const {
  const CaseEntry* entry = find(case_id);
  if (entry == nullptr || attempt == 0) return false;
  if (entry->stage == CaseStage::Leased)
    return entry->holder == id && attempt == static_cast<std::uint32_t>(entry->attempts);
  if (entry->stage != CaseStage::Pending) return false;
  auto ended = ended_.find(case_id);
  return ended != ended_.end() && !name.empty() && ended->second.worker == name &&
         static_cast<std::uint32_t>(ended->second.attempt) == attempt;
}

void CaseBook::set_stage(CaseEntry& entry, std::int64_t case_id, CaseStage stage) {
  ended_.erase(case_id);
  if (entry.stage == CaseStage::Pending) pending_.erase(case_id);
  if (entry.stage == CaseStage::Leased) {
    deadlines_.erase({entry.deadline, case_id});
    entry.holder.clear();
    entry.deadline = 0;
    entry.started = false;
  }
  --counter(counts_, entry.stage);
  entry.stage = stage;
  ++counter(counts_, stage);
  if (stage == CaseStage::Pending) pending_.insert(case_id);
}

int CaseBook::lease(std::int64_t case_id, const WorkerId& worker, TimeMs deadline) {
  CaseEntry& entry = cases_.at(case_id);
  set_stage(entry, case_id, CaseStage::Leased);
  entry.holder = worker;
  entry.deadline = deadline;
  deadlines_.insert({deadline, case_id});
  return ++entry.attempts;
}

bool CaseBook::finish(std::int64_t case_id) {
  auto it = cases_.find(case_id);
  if (it == cases_.end()) return false;
  CaseEntry& entry = it->second;
  if (entry.stage == CaseStage::Done || entry.stage == CaseStage::Failed) return false;
  set_stage(entry, case_id, CaseStage::Done);
  return true;
}

bool CaseBook::exhausted(const CaseEntry& entry, FailureKind kind) const {
  const int seen = entry.failures[slot(kind)];
  const int limit = kind == FailureKind::WorkerLost ? policy_.worker_loss_limit : policy_.same_failure_limit;
  // Only what was charged counts: not the leases voided by a restart, nor those that waited
  // in the prefetch of a worker that was lost.
  int charged = 0;
  for (int n : entry.failures) charged += n;
  return seen >= limit || charged >= policy_.attempt_limit;
}

FailureAction CaseBook::take_back(std::int64_t case_id, std::optional<FailureKind> charge,
                                  const std::string& name) {
  auto it = cases_.find(case_id);
  if (it == cases_.end() || it->second.stage != CaseStage::Leased) return FailureAction::Ignore;
  CaseEntry& entry = it->second;
  const int attempt = entry.attempts;
  FailureAction action = FailureAction::Requeue;
  if (charge) {
    // Its worker may still report this lease's failure: that is the same failure, not another.
    entry.failed_attempts.push_back(static_cast<std::uint32_t>(attempt));
    ++entry.failures[slot(*charge)];
    entry.last_failure = *charge;
    if (exhausted(entry, *charge)) action = FailureAction::Fail;
  }
  set_stage(entry, case_id, action == FailureAction::Fail ? CaseStage::Failed : CaseStage::Pending);
  if (action == FailureAction::Requeue && !name.empty()) ended_[case_id] = {name, attempt};
  return action;
}

void CaseBook::mark_started(std::int64_t case_id, const WorkerId& worker, std::uint32_t attempt) {
  auto it = cases_.find(case_id);
  if (it == cases_.end()) return;
  CaseEntry& entry = it->second;
  if (entry.stage == CaseStage::Leased && entry.holder == worker &&
      static_cast<std::uint32_t>(entry.attempts) == attempt)
    entry.started = true;
}

void CaseBook::transfer(std::int64_t case_id, const WorkerId& from, const WorkerId& to) {
  auto it = cases_.find(case_id);
  if (it != cases_.end() && it->second.stage == CaseStage::Leased && it->second.holder == from)
    it->second.holder = to;
}

FailureAction CaseBook::fail(std::int64_t case_id, FailureKind kind, const WorkerId& worker,
                             std::uint32_t attempt) {
  auto it = cases_.find(case_id);
  if (it == cases_.end()) return FailureAction::Ignore;
  CaseEntry& entry = it->second;
  if (entry.stage == CaseStage::Done || entry.stage == CaseStage::Failed) {
    return FailureAction::Ignore;
  }
  if (attempt != 0) {
    auto& seen = entry.failed_attempts;
    if (std::find(seen.begin(), seen.end(), attempt) != seen.end()) return FailureAction::Ignore;
    seen.push_back(attempt);
  }
  ++entry.failures[slot(kind)];
  entry.last_failure = kind;
  if (exhausted(entry, kind)) {
    set_stage(entry, case_id, CaseStage::Failed);
    return FailureAction::Fail;
  }
  // A report from a worker that no longer holds the case (it was taken back
  // and leased again) counts, but the current holder keeps its lease.
  const bool held_by_other = entry.stage == CaseStage::Leased && !worker.empty() && entry.holder != worker;
  if (held_by_other || entry.stage == CaseStage::Pending) return FailureAction::Counted;
  set_stage(entry, case_id, CaseStage::Pending);
  return FailureAction::Requeue;
}

std::vector<std::int64_t> CaseBook::overdue(TimeMs now) const {
  std::vector<std::int64_t> out;
  for (const auto& [deadline, case_id] : deadlines_) {
    if (deadline > now) break;
    out.push_back(case_id);
  }
  return out;
}

}  // namespace vivfarm::coordinator
