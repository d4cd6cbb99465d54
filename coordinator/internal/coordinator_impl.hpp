// Internal to coordinator/: the state of a running coordinator, shared by its
// loop (coordinator.cpp), its message handlers (coordinator_messages.cpp) and
// its commit step (coordinator_commit.cpp). One thread.
#pragma once

#include <chrono>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <zmq.hpp>
#include <zmq_addon.hpp>

#include "coordinator/case_scheduler.hpp"
#include "coordinator/coordinator.hpp"
#include "coordinator/internal/connection_guard.hpp"
#include "coordinator/internal/refusal_log.hpp"
#include "coordinator/internal/study_catalog.hpp"
#include "coordinator/rate_meter.hpp"
#include "coordinator/stored_cases.hpp"
#include "results/robust_study.hpp"
#include "results/study_front.hpp"
#include "storage/case_update_batch.hpp"

namespace vivfarm::coordinator {

// An outcome to acknowledge once the batch holding it is committed.
struct PendingAck {
  WorkerId peer;
  std::string study_key;
  std::int64_t case_id = 0;
  std::uint32_t attempt = 0;
};

struct Coordinator::Impl {
  Impl(CoordinatorConfig config_in, storage::StudyDb db_in, StudyCatalog catalog_in,
       CaseScheduler scheduler_in);

  // --- start-up (coordinator.cpp) ---
  // A plain study, paged: the scheduler holds the cases in flight, read from `stored`.
  static Expected<std::unique_ptr<Impl>> open_paged(const CoordinatorConfig& config, storage::StudyDb db,
                                                    study::StudyDefinition definition);
  // A robust study, read whole (its aggregates keep every case's result).
  static Expected<std::unique_ptr<Impl>> open_whole(const CoordinatorConfig& config, storage::StudyDb db);

  // --- loop (coordinator.cpp) ---
  Status serve_once(int poll_timeout_ms);
  void tick();

  // --- admission (coordinator_admission.cpp) ---
  // With a secret key: the ZAP handler, and the ROUTER as a CURVE server. Before bind.
  Status set_up_curve();
  // Answers every waiting ZAP request: admitted only a CURVE key in `authorized`.
  void answer_zap();

  // --- messages (coordinator_messages.cpp) ---
  void receive(std::vector<zmq::message_t>& frames);
  void handle(const WorkerId& peer, const wire::Envelope& envelope);
  void handle_outcome(const WorkerId& peer, const wire::CaseOutcome& outcome);
  void refuse(const WorkerId& peer, wire::RefusalReason reason, const std::string& why);
  void send(const WorkerId& peer, wire::Envelope& envelope);

  // --- commit (coordinator_commit.cpp) ---
  void add_setback(const CaseSetback& setback, const std::string& why,
                   double t_s = std::numeric_limits<double>::quiet_NaN());
  Status commit_and_reply();
  // A robust study's race at a round boundary: decide, record the decision with the next
  // round's cases, and schedule them.
  Status advance_race();
  std::int64_t front_size() const;
  std::optional<std::int64_t> selected_case() const;
  void announce_complete_if_done();
  wire::StatusReply status_reply();
  std::int64_t epoch_ms_of(TimeMs deadline) const;

  CoordinatorConfig config;
  storage::StudyDb db;
  StudyCatalog catalog;
  CaseScheduler scheduler;
  results::StudyFront front{0};                // rebuilt over the study's objectives when it opens
  std::optional<results::RobustStudy> robust;  // a study with scenarios: its aggregates and race
  std::unique_ptr<StoredCases> stored;         // a plain study: where the scheduler pages from
  std::int64_t leases_voided = 0;              // stored leases of a previous coordinator, at start

  zmq::context_t context{1};
  zmq::socket_t router;
  ConnectionGuard guard;                                    // after router: it watches it
  zmq::socket_t zap;                                        // the ZAP handler (REP), when CURVE is on
  std::unordered_map<std::string, std::string> authorized;  // public key bytes -> its name
  std::string endpoint;

  // What the current batch will commit, and what to send once it is committed.
  storage::CaseUpdateBatch batch;
  std::vector<std::size_t> result_events;  // indices in batch of results
  std::int64_t carried_outcomes = 0;       // of the batch's outcomes, those re-sent from before a restart
  std::vector<PendingAck> acks;
  std::vector<Assignment> to_send;

  RateMeter rate;
  RejectedFrames rejected;
  RefusalLog refusal_log;        // one line a second per kind of refusal
  std::uint64_t duplicates = 0;  // late or duplicate outcomes, and foreign ones
  std::unordered_map<WorkerId, TimeMs> last_sent;
  std::unordered_set<WorkerId> told_complete;
  TimeMs started = 0;
  TimeMs next_tick = 0;
  TimeMs last_tick = 0;        // when tick() last ran
  TimeMs complete_since = -1;  // when every case first had an outcome
};

}  // namespace vivfarm::coordinator
