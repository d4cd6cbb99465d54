#include "launch/stop_signals.hpp"

namespace vivfarm::launch {
namespace {

// A signal handler reaches only globals; a lock-free atomic is safe to set from one.
std::atomic<bool> g_stop_requested{false};
static_assert(std::atomic<bool>::is_always_lock_free);

void on_stop_signal(int) { g_stop_requested.store(true); }

}  // namespace

StopSignals::StopSignals() {
  g_stop_requested.store(false);
  struct sigaction action {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // as signal() sets it: reads and waits carry on
  sigaction(SIGINT, &action, &previous_int_);
  sigaction(SIGTERM, &action, &previous_term_);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &previous_int_, nullptr);
  sigaction(SIGTERM, &previous_term_, nullptr);
}

const std::atomic<bool>& StopSignals::requested() const { return g_stop_requested; }

}  // namespace vivfarm::launch
