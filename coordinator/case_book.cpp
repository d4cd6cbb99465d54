#include "coordinator/case_book.hpp"

#include <algorithm>
#include <limits>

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

// A case as add and the store's reads take it in.
CaseEntry entry_of(const CaseStanding& standing) {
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
  return entry;
}

}  // namespace

void CaseBook::add(std::int64_t case_id, const CaseStanding& standing) { hold(case_id, standing, true); }

void CaseBook::hold(std::int64_t case_id, const CaseStanding& standing, bool counted) {
  // A case paged in twice (a stored lease, voided, is pending in the store too) is held once.
  if (!counted && cases_.count(case_id) != 0) return;
  CaseEntry entry = entry_of(standing);
  // The worker of a voided lease may still report it (it re-sends its outbox to a restarted
  // coordinator): its outcome counts until the case is leased again.
  if (standing.stage == CaseStage::Leased && !standing.lease_worker.empty() && standing.attempts > 0)
    ended_[case_id] = {standing.lease_worker, standing.attempts};
  if (entry.stage == CaseStage::Done || entry.stage == CaseStage::Failed) settled_.insert(case_id);
  if (counted) ++counter(counts_, entry.stage);
  if (entry.stage == CaseStage::Pending) pending_.insert(case_id);
  cases_.insert_or_assign(case_id, std::move(entry));
}

void CaseBook::page_from(CaseStore& store, StoredStudy study, std::size_t window) {
  store_ = &store;
  window_ = std::max<std::size_t>(window, 1);
  paged_through_ = std::numeric_limits<std::int64_t>::min();
  drained_ = false;
  counts_ = study.counts;
  settled_ = std::move(study.settled);
  for (const StoredCase& c : study.leased) hold(c.case_id, c.standing, false);
}

void CaseBook::page_in() {
  if (store_ == nullptr || drained_ || !store_status_) return;
  // Every pending case is held already (the last page was read, or cases requeued since).
  if (static_cast<std::int64_t>(pending_.size()) >= counts_.pending) return;
  auto page = store_->pending_after(paged_through_, window_);
  if (!page) {
    store_status_ = page.error();
    return;
  }
  for (const StoredCase& c : *page) {
    if (!settled_.contains(c.case_id)) hold(c.case_id, c.standing, false);
  }
  if (page->size() < window_) drained_ = true;
  if (!page->empty()) paged_through_ = page->back().case_id;
}

std::optional<CaseEntry> CaseBook::stored_entry(std::int64_t case_id) {
  if (store_ == nullptr || !store_status_) return std::nullopt;
  auto standing = store_->standing(case_id);
  if (!standing) {
    store_status_ = standing.error();
    return std::nullopt;
  }
  if (!*standing) return std::nullopt;
  return entry_of(**standing);
}

std::vector<std::int64_t> CaseBook::release_settled() {
  std::vector<std::int64_t> released;
  released.swap(newly_settled_);
  for (std::int64_t case_id : released) cases_.erase(case_id);
  return released;
}

const CaseEntry* CaseBook::find(std::int64_t case_id) const {
  auto it = cases_.find(case_id);
  return it == cases_.end() ? nullptr : &it->second;
}

std::optional<std::int64_t> CaseBook::next_pending() {
  if (pending_.empty()) page_in();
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
  if (stage == CaseStage::Done || stage == CaseStage::Failed) {
    settled_.insert(case_id);
    newly_settled_.push_back(case_id);
  }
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
