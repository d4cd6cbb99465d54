#include "coordinator/rate_meter.hpp"

#include <algorithm>

namespace vivfarm::coordinator {

void RateMeter::record(TimeMs now, std::int64_t count) {
  if (count <= 0) return;
  if (first_ < 0) first_ = now;
  const TimeMs second = now - now % 1000;
  if (!buckets_.empty() && buckets_.back().first == second) {
    buckets_.back().second += count;
  } else {
    buckets_.emplace_back(second, count);
  }
  in_window_ += count;
  trim(now);
}

void RateMeter::trim(TimeMs now) {
  while (!buckets_.empty() && buckets_.front().first + 1000 <= now - window_ms_) {
    in_window_ -= buckets_.front().second;
    buckets_.pop_front();
  }
}

double RateMeter::per_second(TimeMs now) {
  trim(now);
  if (first_ < 0 || in_window_ == 0) return 0.0;
  // Young meters divide by their age, not the full window; at least 1 s so
  // that the first few events do not read as a huge rate.
  const TimeMs span = std::clamp<TimeMs>(now - first_, 1000, window_ms_);
  return static_cast<double>(in_window_) * 1000.0 / static_cast<double>(span);
}

double RateMeter::eta_s(TimeMs now, std::int64_t remaining) {
  const double rate = per_second(now);
  if (remaining <= 0) return 0.0;
  return rate > 0 ? static_cast<double>(remaining) / rate : -1.0;
}

}  // namespace vivfarm::coordinator
