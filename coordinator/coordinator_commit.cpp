// The coordinator's commit step: everything decided since the last commit
// (results, failures, requeues, new leases) goes to the database in one
// transaction; only then are outcomes acknowledged, the front updated and
// new cases sent.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <variant>

#include "coordinator/internal/coordinator_impl.hpp"
#include "proto/frame_codec.hpp"

namespace vivfarm::coordinator {

void Coordinator::Impl::add_setback(const CaseSetback& setback, const std::string& why, double t_s) {
  switch (setback.action) {
    case FailureAction::Requeue: {
      // An uncharged requeue keeps the reason the case last came back (a restart seeds one
      // failure of the stored reason), or none.
      const CaseEntry* entry = scheduler.find_case(setback.case_id);
      const std::string kind = setback.charged                           ? to_string(setback.kind)
                               : entry != nullptr && entry->last_failure ? to_string(*entry->last_failure)
                                                                         : "";
      batch.requeue({setback.case_id, kind, why});
      // A peer that takes a thousand cases and falls silent must not write a thousand lines.
      if (auto left_out = refusal_log.admit("requeue", 50))
        spdlog::info(
            "coordinator: case {} back to pending ({}, attempt {}): {}{}", setback.case_id,
            setback.charged ? to_string(setback.kind) : "uncharged", setback.attempts, why,
            *left_out > 0 ? " (" + std::to_string(*left_out) + " more in the last second not logged)" : "");
    }
      return;
    case FailureAction::Fail: {
      storage::CaseFailure failure;
      failure.case_id = setback.case_id;
      failure.kind = to_string(setback.kind);
      failure.message = why;
      failure.t_s = t_s;
      failure.worker = setback.worker_name;
      batch.failure(std::move(failure));
      spdlog::warn("coordinator: case {} failed ({}, after {} attempts): {}", setback.case_id,
                   to_string(setback.kind), setback.attempts, why);
      return;
    }
    case FailureAction::Counted:
    case FailureAction::Ignore:
      return;
  }
}

Status Coordinator::Impl::commit_and_reply() {
  // A page of cases that could not be read (the scheduler stops paging at the first): the
  // study cannot be served on, and nothing uncommitted is acknowledged.
  if (const Status& read = scheduler.store_status(); !read) {
    return Error{"coordinator: reading the cases of " + config.db_path + " failed (" +
                 std::to_string(batch.size()) +
                 " changes not committed, none acknowledged): " + read.error().message};
  }
  if (!batch.empty()) {
    auto report = db.apply(batch);
    if (!report) {
      return Error{"coordinator: commit to " + config.db_path + " failed (" + std::to_string(batch.size()) +
                   " changes, none acknowledged): " + report.error().message};
    }
    const TimeMs now = scheduler.now();
    for (std::size_t index : result_events) {
      const auto& result = std::get<storage::CaseResult>(batch.events()[index]);
      if (report->outcomes[index] != storage::EventOutcome::applied) {
        // The scheduler and the database agree on what is final; if they
        // ever do not, the database wins and nothing is offered twice.
        ++duplicates;
        spdlog::warn("coordinator: case {} result not recorded by the database ({})", result.case_id,
                     storage::to_string(report->outcomes[index]));
        continue;
      }
      if (robust) {
        robust->offer_result(result);
      } else {
        results::offer_result(front, result, catalog.is_baseline(result.case_id));
      }
      spdlog::debug("coordinator: case {} done on {}", result.case_id, result.worker);
    }
    if (robust) {
      for (std::size_t i = 0; i < batch.events().size(); ++i) {
        const auto* failure = std::get_if<storage::CaseFailure>(&batch.events()[i]);
        if (failure && report->outcomes[i] == storage::EventOutcome::applied)
          robust->offer_failure(failure->case_id);
      }
    }
    // The rate is of work handed out here; outcomes re-sent from before a restart would
    // make the first seconds' ETA far too short.
    rate.record(now, std::max<std::int64_t>(
                         0, report->results_recorded + report->failures_recorded - carried_outcomes));
    batch.clear();
    result_events.clear();
    carried_outcomes = 0;
  }
  // The cases whose outcome is now committed are held no more (a plain study's scheduler
  // holds only the cases in flight; a later outcome for one is known final by a bit).
  for (std::int64_t case_id : scheduler.release_settled()) catalog.forget(case_id);
  for (const PendingAck& pending : acks) {
    wire::Envelope envelope = proto::make_envelope();
    wire::OutcomeAck* ack = envelope.mutable_ack();
    ack->set_study_key(pending.study_key);
    ack->set_case_id(pending.case_id);
    ack->set_attempt(pending.attempt);
    send(pending.peer, envelope);
  }
  acks.clear();
  if (robust && robust->decision_due()) {
    if (Status advanced = advance_race(); !advanced) return advanced;
  }
  // The rate is measured from the first case handed out (workers may join long after the
  // coordinator starts).
  if (!to_send.empty()) rate.start(scheduler.now());
  for (const Assignment& a : to_send) {
    wire::Envelope envelope = proto::make_envelope();
    *envelope.mutable_assignment() = catalog.assignment(a.case_id, a.attempt);
    send(a.worker, envelope);
  }
  to_send.clear();
  return ok_status();
}

Status Coordinator::Impl::advance_race() {
  const auto t0 = std::chrono::steady_clock::now();
  const int round = robust->current_round();
  const results::RaceDecision decision = robust->decide();
  const std::vector<study::CaseDef> next = robust->next_round_cases(decision, robust->next_case_id());
  storage::RaceRoundRecord record;
  record.round = round;
  record.scenarios = robust->race_state().scenarios;
  record.decision_json = results::decision_to_json(decision);
  if (Status recorded = db.record_race_round(record, next); !recorded) {
    return Error{"coordinator: recording the race's round " + std::to_string(round) + " in " +
                 config.db_path + " failed: " + recorded.error().message};
  }
  robust->apply_decision(round, decision);
  CaseStanding pending;
  pending.stage = CaseStage::Pending;
  for (const study::CaseDef& c : next) {
    robust->add_case(c, storage::CaseState::pending);
    catalog.add_case(c);
    scheduler.add_case(c.id, pending);
  }
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  spdlog::info(
      "coordinator: race round {} decided in {:.0f} ms: {} scenarios, {} designs stop, {} go on{}; selected "
      "{} "
      "(probability best {:.3f}{}); {}",
      round, ms, record.scenarios, decision.stopped.size(), decision.continuing.size(),
      next.empty() ? "" : " to " + std::to_string(decision.next_scenarios) + " scenarios",
      decision.selected ? std::to_string(*decision.selected) : std::string("none"), decision.p_best,
      decision.resolved ? ", resolved" : "",
      next.empty() ? std::string("the race ends: ") + results::to_string(decision.ending)
                   : std::to_string(next.size()) + " cases added");
  return ok_status();
}

std::int64_t Coordinator::Impl::front_size() const {
  return robust ? static_cast<std::int64_t>(robust->front().size())
                : static_cast<std::int64_t>(front.archive.size());
}

std::optional<std::int64_t> Coordinator::Impl::selected_case() const {
  return robust ? robust->selected() : front.selected;
}

void Coordinator::Impl::announce_complete_if_done() {
  if (!scheduler.complete()) return;
  if (complete_since < 0) {
    complete_since = scheduler.now();
    const CaseCounts& counts = scheduler.counts();
    spdlog::info("coordinator: study complete: {} done, {} failed; front {} designs", counts.done,
                 counts.failed, front_size());
  }
  for (const WorkerId& id : scheduler.roster().ids()) {
    if (!told_complete.insert(id).second) continue;
    wire::Envelope envelope = proto::make_envelope();
    envelope.mutable_study_complete()->set_study_key(catalog.study_key());
    send(id, envelope);
  }
}

wire::StatusReply Coordinator::Impl::status_reply() {
  const TimeMs now = scheduler.now();
  const CaseCounts& counts = scheduler.counts();
  wire::StatusReply reply;
  reply.set_study_key(catalog.study_key());
  reply.set_cases_total(static_cast<std::uint64_t>(counts.total()));
  reply.set_done(static_cast<std::uint64_t>(counts.done));
  reply.set_failed(static_cast<std::uint64_t>(counts.failed));
  reply.set_pending(static_cast<std::uint64_t>(counts.pending));
  reply.set_running(static_cast<std::uint64_t>(counts.leased));
  reply.set_workers_alive(static_cast<std::uint32_t>(scheduler.roster().size()));
  reply.set_worker_slots(static_cast<std::uint32_t>(scheduler.roster().total_jobs()));
  reply.set_results_per_s(rate.per_second(now));
  reply.set_eta_s(rate.eta_s(now, counts.pending + counts.leased));
  wire::RejectedFrames* r = reply.mutable_rejected();
  r->set_malformed(rejected.malformed);
  r->set_oversized(rejected.oversized);
  r->set_wrong_version(rejected.wrong_version);
  r->set_unauthorized(rejected.unauthorized);
  r->set_unexpected(rejected.unexpected);
  r->set_refused_keys(rejected.refused_keys);
  r->set_outcomes_not_held(rejected.outcomes_not_held);
  r->set_outcomes_invalid(rejected.outcomes_invalid);
  r->set_silent_connections(rejected.silent_connections);
  r->set_hoarding_connections(rejected.hoarding_connections);
  r->set_connections_beyond_limit(rejected.connections_beyond_limit);
  reply.set_connections(static_cast<std::uint32_t>(guard.open_connections()));
  reply.set_buffered_bytes(guard.held_bytes());
  reply.set_duplicates(duplicates);
  reply.set_front_size(static_cast<std::uint64_t>(front_size()));
  const std::optional<std::int64_t> selected = selected_case();
  reply.set_selected_case(selected ? *selected : -1);
  reply.set_uptime_s(static_cast<double>(now - started) / 1000.0);
  reply.set_retries(static_cast<std::uint64_t>(scheduler.retries()));
  return reply;
}

}  // namespace vivfarm::coordinator
