#include "coordinator/scheduling_policy.hpp"

#include <chrono>

namespace vivfarm::coordinator {

Clock steady_clock_ms() {
  return [] {
    return std::chrono::duration_cast<std::chrono::milliseconds>(
               std::chrono::steady_clock::now().time_since_epoch())
        .count();
  };
}

const char* to_string(FailureKind kind) {
  switch (kind) {
    case FailureKind::Diverged:
      return "diverged";
    case FailureKind::Invalid:
      return "invalid";
    case FailureKind::Timeout:
      return "timeout";
    case FailureKind::Error:
      return "error";
    case FailureKind::WorkerLost:
      return "worker_lost";
  }
  return "error";
}

std::optional<FailureKind> failure_kind_from_string(std::string_view text) {
  for (FailureKind kind : {FailureKind::Diverged, FailureKind::Invalid, FailureKind::Timeout,
                           FailureKind::Error, FailureKind::WorkerLost}) {
    if (text == to_string(kind)) return kind;
  }
  return std::nullopt;
}

}  // namespace vivfarm::coordinator
