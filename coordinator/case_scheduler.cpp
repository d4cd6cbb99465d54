#include "coordinator/case_scheduler.hpp"

#include <algorithm>
#include <utility>

namespace vivfarm::coordinator {

CaseScheduler::CaseScheduler(SchedulingPolicy policy, Clock clock)
    : policy_(policy), clock_(std::move(clock)), book_(policy) {}

void CaseScheduler::add_case(std::int64_t case_id, const CaseStanding& standing) {
  book_.add(case_id, standing);
}

std::size_t CaseScheduler::worker_ready(const WorkerId& id, std::string name, int jobs, int credit,
                                        std::uint64_t instance) {
  std::set<std::int64_t> held;
  if (std::optional<WorkerId> old = roster_.other_with_instance(id, instance)) {
    held = roster_.remove(*old);
    for (std::int64_t case_id : held) book_.transfer(case_id, *old, id);
  }
  roster_.ready(id, std::move(name), jobs, credit, clock_(), instance);
  for (std::int64_t case_id : held) roster_.hold(id, case_id);
  return held.size();
}

void CaseScheduler::heard_from(const WorkerId& id) { roster_.heard(id, clock_()); }

void CaseScheduler::add_credit(const WorkerId& id, int cases) { roster_.add_credit(id, cases); }

void CaseScheduler::case_started(const WorkerId& id, std::int64_t case_id, std::uint32_t attempt) {
  const WorkerEntry* worker = roster_.find(id);
  if (worker == nullptr || worker->leases.count(case_id) == 0) return;
  int running = 0;
  for (std::int64_t held : worker->leases) {
    const CaseEntry* entry = book_.find(held);
    if (entry != nullptr && entry->started) ++running;
  }
  // A peer that says it runs more cases than it has threads cannot make them all count.
  if (running >= std::max(worker->jobs, 1)) return;
  book_.mark_started(case_id, id, attempt);
}

std::vector<Assignment> CaseScheduler::assign() {
  std::vector<Assignment> out;
  const TimeMs now = clock_();
  while (auto case_id = book_.next_pending()) {
    auto worker = roster_.next_turn();
    if (!worker) break;
    const TimeMs deadline = now + policy_.lease_duration_ms;
    const int attempt = book_.lease(*case_id, *worker, deadline);
    roster_.spend(*worker, *case_id);
    out.push_back({std::move(*worker), *case_id, attempt, deadline});
  }
  return out;
}

OutcomeDecision CaseScheduler::on_outcome(const WorkerId& from, std::int64_t case_id,
                                          std::optional<FailureKind> failure, std::uint32_t attempt) {
  OutcomeDecision decision;
  const CaseEntry* entry = book_.find(case_id);
  std::optional<CaseEntry> stored;
  if (entry == nullptr) {
    // Not held: final (and released), pending and not paged in yet, or no such case. A case
    // not paged in was never leased here, so nobody holds it: the store's standing tells only
    // whether the outcome is late (for a lease before a restart) or not held at all.
    if (book_.settled(case_id)) return decision;
    stored = book_.stored_entry(case_id);
    if (!stored) return decision;
    entry = &*stored;
  }
  if (entry->stage == CaseStage::Done || entry->stage == CaseStage::Failed) return decision;
  const WorkerEntry* sender = roster_.find(from);
  if (!book_.held_by(case_id, from, sender != nullptr ? sender->name : std::string{}, attempt)) {
    const auto& counted = entry->failed_attempts;
    const bool late = attempt != 0 && (attempt < static_cast<std::uint32_t>(entry->attempts) ||
                                       std::find(counted.begin(), counted.end(), attempt) != counted.end());
    decision.not_held = !late;
    return decision;
  }
  const WorkerId holder = entry->stage == CaseStage::Leased ? entry->holder : WorkerId{};
  decision.leased_here = !holder.empty();
  if (!failure) {
    if (!book_.finish(case_id)) return decision;
    // Whoever held it (perhaps another worker, after a take-back) holds it no more.
    if (!holder.empty()) roster_.release(holder, case_id);
    decision.verdict = OutcomeDecision::Verdict::Record;
    return decision;
  }
  const FailureAction action = book_.fail(case_id, *failure, from, attempt);
  if (action == FailureAction::Ignore) return decision;
  if (action != FailureAction::Counted && !holder.empty()) roster_.release(holder, case_id);
  if (action == FailureAction::Requeue) ++retries_;
  const WorkerEntry* worker = roster_.find(from);
  decision.verdict = OutcomeDecision::Verdict::Setback;
  decision.setback = {case_id,
                      *failure,
                      action,
                      true,
                      worker != nullptr ? worker->name : std::string{},
                      book_.find(case_id)->attempts};
  return decision;
}

CaseSetback CaseScheduler::take_back(std::int64_t case_id, std::optional<FailureKind> charge,
                                     const std::string& worker_name) {
  const FailureAction action = book_.take_back(case_id, charge, worker_name);
  if (action == FailureAction::Requeue) ++retries_;
  const CaseEntry* entry = book_.find(case_id);
  return {case_id,     charge.value_or(FailureKind::WorkerLost), action, charge.has_value(),
          worker_name, entry != nullptr ? entry->attempts : 0};
}

Expiry CaseScheduler::expire() {
  Expiry expiry;
  const TimeMs now = clock_();
  for (const WorkerId& id : roster_.silent_since(now - policy_.peer_timeout_ms)) {
    const std::string name = roster_.find(id)->name;
    for (std::int64_t case_id : roster_.remove(id)) {
      const CaseEntry* entry = book_.find(case_id);
      if (entry == nullptr || entry->stage != CaseStage::Leased) continue;
      const bool started = entry->started;
      CaseSetback setback =
          take_back(case_id, started ? std::optional(FailureKind::WorkerLost) : std::nullopt, name);
      if (setback.action != FailureAction::Ignore) expiry.setbacks.push_back(std::move(setback));
    }
    expiry.dropped.push_back(id);
  }
  for (std::int64_t case_id : book_.overdue(now)) {
    const CaseEntry* entry = book_.find(case_id);
    const WorkerId holder = entry->holder;
    const WorkerEntry* worker = roster_.find(holder);
    const std::string name = worker != nullptr ? worker->name : std::string{};
    roster_.release(holder, case_id);
    expiry.setbacks.push_back(take_back(case_id, FailureKind::Timeout, name));
  }
  return expiry;
}

}  // namespace vivfarm::coordinator
