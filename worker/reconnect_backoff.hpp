// Exponential reconnect back-off: the delay doubles from min to max after each
// failed attempt and goes back to min once the coordinator is heard again.
#pragma once

#include <algorithm>
#include <chrono>

namespace vivfarm::worker {

class ReconnectBackoff {
 public:
  ReconnectBackoff(std::chrono::milliseconds min, std::chrono::milliseconds max)
      : min_(min), max_(std::max(min, max)), next_(min) {}

  // The delay to wait before the next attempt; doubles the one after.
  std::chrono::milliseconds next() {
    const std::chrono::milliseconds now = next_;
    next_ = std::min(next_ * 2, max_);
    return now;
  }
  void reset() { next_ = min_; }

 private:
  std::chrono::milliseconds min_, max_, next_;
};

}  // namespace vivfarm::worker
