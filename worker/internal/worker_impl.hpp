// Internal to worker/: the state of a running worker. One thread (the main
// loop) owns all of it; the solver threads only see SolverPool.
#pragma once

#include <chrono>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <zmq.hpp>

#include "worker/internal/solver_pool.hpp"
#include "worker/reconnect_backoff.hpp"
#include "worker/text_cache.hpp"
#include "worker/worker.hpp"

namespace vivfarm::worker {

using SteadyTime = std::chrono::steady_clock::time_point;

struct Worker::Impl {
  explicit Impl(WorkerConfig config_in);

  // --- session (worker.cpp) ---
  void open_session();
  void announce();
  void send(wire::Envelope& envelope);
  void wait_backoff(const std::atomic<bool>& stop);

  // --- messages (worker_messages.cpp) ---
  void on_frame(const zmq::message_t& frame);
  void on_assignment(const wire::CaseAssignment& assignment, SteadyTime arrived);
  void on_text(const wire::TextReply& reply);
  void dispatch_or_wait(wire::CaseAssignment assignment, SteadyTime arrived);
  void finish(wire::CaseOutcome outcome);
  // Takes the finished and the newly started cases from the pool: outcomes first, so that the
  // coordinator hears a thread is free before it hears what the thread took up next.
  void collect();
  void send_started(const wire::CaseOutcome& header);
  void resend_unacknowledged(SteadyTime now);

  struct Waiting {
    wire::CaseAssignment assignment;
    SteadyTime arrived;
  };
  struct Unacknowledged {
    wire::CaseOutcome outcome;  // credit 0: a re-send frees no slot
    SteadyTime sent;
  };

  WorkerConfig config;
  int slots = 1;  // jobs + prefetch: cases held at most
  zmq::context_t context{1};
  zmq::socket_t wake;  // PULL, woken by the solver threads
  std::string wake_endpoint;
  std::unique_ptr<zmq::socket_t> dealer;  // recreated on every reconnect
  std::unique_ptr<SolverPool> pool;       // before context in destruction order
  TextCache texts;
  ReconnectBackoff backoff;
  WorkerCounters counters;

  int held = 0;  // cases received whose outcome has not been produced yet
  std::map<std::string, std::vector<Waiting>> awaiting;  // missing text hash -> cases
  std::map<std::string, Unacknowledged> outbox;          // outcome key -> outcome
  std::map<std::string, wire::CaseOutcome> running;      // outcome key -> header, of started cases
  std::uint64_t instance = 0;                            // random, the same in every session
  SteadyTime last_heard{}, last_sent{}, last_ready{};
  bool complete = false;
  std::optional<Error> fatal;
};

std::string outcome_key(const std::string& study_key, std::int64_t case_id, std::uint32_t attempt);

}  // namespace vivfarm::worker
