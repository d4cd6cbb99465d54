// SIGINT and SIGTERM as a request to stop: while a StopSignals lives, either signal sets
// requested() instead of ending the process, so a supervisor can stop its children first
// and then end (and a signal to the supervisor reaches its children as SIGTERM). The
// dispositions it replaced come back when it goes. One at a time per process; the flag
// may be read from any thread.
#pragma once

#include <signal.h>

#include <atomic>

namespace vivfarm::launch {

class StopSignals {
 public:
  StopSignals();  // the flag starts clear
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  const std::atomic<bool>& requested() const;

 private:
  struct sigaction previous_int_ {};
  struct sigaction previous_term_ {};
};

}  // namespace vivfarm::launch
