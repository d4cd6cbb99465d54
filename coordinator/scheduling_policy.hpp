// The vocabulary of the coordinator's decisions: its clock, how it names
// workers, the kinds of failure and the limits that end a case.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "proto/protocol.hpp"

namespace vivfarm::coordinator {

// Milliseconds on the scheduler's clock. Only differences matter: the
// coordinator feeds a monotonic clock, tests feed a hand-stepped one.
using TimeMs = std::int64_t;
using Clock = std::function<TimeMs()>;

// A monotonic clock in ms (std::chrono::steady_clock).
Clock steady_clock_ms();

// A worker connection as the ROUTER names it (its routing id, opaque bytes).
// A worker that reconnects gets a new id: a new connection is a new worker.
using WorkerId = std::string;

enum class FailureKind {
  Diverged,    // the solver blew up
  Invalid,     // the case's input was refused
  Timeout,     // ran out of wall time, or its lease ran out
  Error,       // the worker could not run it
  WorkerLost,  // the worker holding it fell silent
};

// "diverged", "invalid", "timeout", "error", "worker_lost": the spelling stored.
const char* to_string(FailureKind kind);
std::optional<FailureKind> failure_kind_from_string(std::string_view text);

struct SchedulingPolicy {
  // A case that fails the same way (diverged, invalid, timeout, error) this
  // many times is recorded failed: these failures repeat on any worker.
  int same_failure_limit = 2;
  // A case whose worker was lost this many times is recorded failed
  // (worker_lost): it may be what kills its workers.
  int worker_loss_limit = 3;
  // Any case leased this many times without an outcome is recorded failed
  // with its last reason, whatever the mix of reasons.
  int attempt_limit = 8;
  // A worker silent for this long is dropped and its cases requeued.
  TimeMs peer_timeout_ms = proto::kPeerTimeout.count();
  // A lease not answered within this long is taken back (kind Timeout). It
  // must exceed the worker's own wall limit so that the worker reports first.
  TimeMs lease_duration_ms =
      static_cast<TimeMs>(proto::kDefaultCaseWallLimitS * 1000.0) + proto::kLeaseGrace.count();
};

}  // namespace vivfarm::coordinator
