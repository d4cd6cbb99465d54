// Writing a study: leases, requeues, results and failures, applied in order in
// one transaction per batch. Done and failed are final states: every UPDATE
// below only touches a case that is pending or leased, which is what makes a
// case's outcome exactly-once.
#include <type_traits>

#include "storage/internal/study_db_impl.hpp"

namespace vivfarm::storage {

Expected<WriterStatements> WriterStatements::prepare(sqlite::Connection& connection) {
  WriterStatements s;
  struct Entry {
    sqlite::Statement* target;
    const char* sql;
  };
  const Entry entries[] = {
      {&s.lease,
       "UPDATE cases SET state = 'leased', lease_worker = ?2, lease_deadline_ms = ?3,"
       " attempts = attempts + 1 WHERE id = ?1 AND state IN ('pending', 'leased')"},
      {&s.requeue,
       "UPDATE cases SET state = 'pending', lease_worker = NULL, lease_deadline_ms = NULL,"
       " failure_kind = CASE WHEN ?2 <> '' THEN ?2 ELSE failure_kind END,"
       " failure_message = CASE WHEN ?2 <> '' THEN ?3 ELSE failure_message END"
       " WHERE id = ?1 AND state IN ('pending', 'leased')"},
      {&s.mark_done,
       "UPDATE cases SET state = 'done', lease_worker = NULL, lease_deadline_ms = NULL"
       " WHERE id = ?1 AND state IN ('pending', 'leased')"},
      {&s.insert_result,
       "INSERT INTO results (case_id, e_viv, e_drag, p2p_json, steps, dt_s, scheme,"
       " wall_s, worker, recorded_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"},
      {&s.mark_failed,
       "UPDATE cases SET state = 'failed', lease_worker = NULL, lease_deadline_ms = NULL,"
       " failure_kind = ?2, failure_message = ?3, failure_t_s = ?4, failure_worker = ?5"
       " WHERE id = ?1 AND state IN ('pending', 'leased')"},
      {&s.case_exists, "SELECT 1 FROM cases WHERE id = ?1"},
  };
  for (const auto& entry : entries) {
    auto stmt = connection.prepare(entry.sql);
    if (!stmt) return stmt.error();
    *entry.target = std::move(*stmt);
  }
  return s;
}

namespace {

// An UPDATE that changed nothing: the case is final (or does not exist).
Expected<EventOutcome> not_applied(WriterStatements& s, std::int64_t case_id, EventOutcome if_exists) {
  s.case_exists.bind(1, case_id);
  auto rc = s.case_exists.step();
  s.case_exists.reset();
  if (!rc) return rc.error();
  return *rc == SQLITE_ROW ? if_exists : EventOutcome::unknown_case;
}

Expected<EventOutcome> apply_one(sqlite::Connection& db, WriterStatements& s, const CaseLease& e) {
  s.lease.bind(1, e.case_id);
  s.lease.bind(2, e.worker);
  s.lease.bind(3, e.deadline_ms);
  if (auto st = s.lease.run(); !st) return st.error();
  if (db.changes() == 1) return EventOutcome::applied;
  return not_applied(s, e.case_id, EventOutcome::stale);
}

Expected<EventOutcome> apply_one(sqlite::Connection& db, WriterStatements& s, const CaseRequeue& e) {
  s.requeue.bind(1, e.case_id);
  s.requeue.bind(2, e.kind);
  s.requeue.bind(3, e.message);
  if (auto st = s.requeue.run(); !st) return st.error();
  if (db.changes() == 1) return EventOutcome::applied;
  return not_applied(s, e.case_id, EventOutcome::stale);
}

Expected<EventOutcome> apply_one(sqlite::Connection& db, WriterStatements& s, const CaseResult& e) {
  s.mark_done.bind(1, e.case_id);
  if (auto st = s.mark_done.run(); !st) return st.error();
  if (db.changes() != 1) return not_applied(s, e.case_id, EventOutcome::duplicate);
  auto& ins = s.insert_result;
  ins.bind(1, e.case_id);
  ins.bind(2, e.metrics.e_viv);
  ins.bind(3, e.metrics.e_drag);
  ins.bind(4, p2p_json(e.metrics.p2p));
  ins.bind(5, e.stats.steps);
  ins.bind(6, e.stats.dt_s);
  ins.bind(7, e.stats.scheme);
  ins.bind(8, e.wall_s);
  ins.bind(9, e.worker);
  ins.bind(10, e.recorded_ms != 0 ? e.recorded_ms : now_ms());
  if (auto st = ins.run(); !st) return st.error();
  return EventOutcome::applied;
}

Expected<EventOutcome> apply_one(sqlite::Connection& db, WriterStatements& s, const CaseFailure& e) {
  s.mark_failed.bind(1, e.case_id);
  s.mark_failed.bind(2, e.kind);
  s.mark_failed.bind(3, e.message);
  s.mark_failed.bind(4, e.t_s);
  s.mark_failed.bind(5, e.worker);
  if (auto st = s.mark_failed.run(); !st) return st.error();
  if (db.changes() == 1) return EventOutcome::applied;
  return not_applied(s, e.case_id, EventOutcome::duplicate);
}

void count(BatchReport& report, const CaseEvent& event, EventOutcome outcome) {
  report.outcomes.push_back(outcome);
  switch (outcome) {
    case EventOutcome::applied:
      if (std::holds_alternative<CaseResult>(event)) ++report.results_recorded;
      if (std::holds_alternative<CaseFailure>(event)) ++report.failures_recorded;
      break;
    case EventOutcome::duplicate:
      ++report.duplicates;
      break;
    case EventOutcome::stale:
      ++report.stale;
      break;
    case EventOutcome::unknown_case:
      ++report.unknown;
      break;
  }
}

}  // namespace

Expected<BatchReport> StudyDb::apply(const CaseUpdateBatch& batch) {
  if (!impl_->writer) return Error{"study database " + impl_->path + ": opened read-only"};
  BatchReport report;
  report.outcomes.reserve(batch.size());
  if (batch.empty()) return report;
  auto& db = impl_->connection;
  auto& s = *impl_->writer;
  // IMMEDIATE: take the write lock at BEGIN, so a busy database fails here and
  // never halfway through the batch.
  if (auto st = db.exec("BEGIN IMMEDIATE"); !st) return st.error();
  for (const auto& event : batch.events()) {
    auto outcome = std::visit([&](const auto& e) { return apply_one(db, s, e); }, event);
    if (!outcome) return impl_->abort(outcome.error());
    count(report, event, *outcome);
  }
  if (auto st = db.exec("COMMIT"); !st) return impl_->abort(st.error());
  return report;
}

Expected<BatchReport> StudyDb::mark_leased(const std::vector<std::int64_t>& case_ids,
                                           const std::string& worker, std::int64_t deadline_ms) {
  CaseUpdateBatch batch;
  for (auto id : case_ids) batch.lease({id, worker, deadline_ms});
  return apply(batch);
}

Expected<BatchReport> StudyDb::release_leases(const std::vector<std::int64_t>& case_ids) {
  CaseUpdateBatch batch;
  for (auto id : case_ids) batch.requeue({id, {}, {}});
  return apply(batch);
}

Expected<std::int64_t> StudyDb::reset_leases() {
  if (!impl_->writer) return Error{"study database " + impl_->path + ": opened read-only"};
  auto& db = impl_->connection;
  if (auto st = db.exec("UPDATE cases SET state = 'pending', lease_worker = NULL,"
                        " lease_deadline_ms = NULL WHERE state = 'leased'");
      !st) {
    return st.error();
  }
  return db.changes();
}

Status StudyDb::record_race_round(const RaceRoundRecord& decision,
                                  const std::vector<study::CaseDef>& next_cases) {
  if (!impl_->writer) return Error{"study database " + impl_->path + ": opened read-only"};
  auto& db = impl_->connection;
  if (auto st = db.exec("BEGIN IMMEDIATE"); !st) return st;
  Status written = [&]() -> Status {
    auto stmt = db.prepare(
        "INSERT INTO race_rounds (round, scenarios, decision_json, recorded_ms) VALUES (?, ?, ?, ?)");
    if (!stmt) return stmt.error();
    stmt->bind(1, decision.round);
    stmt->bind(2, decision.scenarios);
    stmt->bind(3, decision.decision_json);
    stmt->bind(4, decision.recorded_ms != 0 ? decision.recorded_ms : now_ms());
    if (auto st = stmt->run(); !st) return st;
    if (auto st = insert_cases(db, next_cases); !st) return st;
    return db.exec("COMMIT");
  }();
  if (!written) return impl_->abort(written.error());
  return ok_status();
}

}  // namespace vivfarm::storage
