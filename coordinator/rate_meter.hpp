// Recent rate of recorded outcomes, for live status and ETA: the count over a
// sliding window of whole seconds, on the scheduler's clock.
#pragma once

#include <cstdint>
#include <deque>
#include <utility>

#include "coordinator/scheduling_policy.hpp"

namespace vivfarm::coordinator {

class RateMeter {
 public:
  explicit RateMeter(TimeMs window_ms = 60000) : window_ms_(window_ms) {}

  // Measures from `now` (when the work began) rather than from the first event, so that
  // the first events after a start do not read as the rate. The first start or event fixes
  // the origin; later starts change nothing.
  void start(TimeMs now) {
    if (first_ < 0) first_ = now;
  }

  void record(TimeMs now, std::int64_t count = 1);
  // Events per second over the window (or since the start or the first event, if younger).
  double per_second(TimeMs now);
  // Seconds to finish `remaining` at the current rate; -1 when the rate is 0.
  double eta_s(TimeMs now, std::int64_t remaining);

 private:
  void trim(TimeMs now);

  TimeMs window_ms_;
  std::deque<std::pair<TimeMs, std::int64_t>> buckets_;  // (second start, count)
  std::int64_t in_window_ = 0;
  TimeMs first_ = -1;
};

}  // namespace vivfarm::coordinator
