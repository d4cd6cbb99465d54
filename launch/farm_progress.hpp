// What a running coordinator says of its study, as plain numbers: the progress a
// supervisor shows, and whether the study is complete.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "base/expected.hpp"

namespace vivfarm::proto {
struct CurveClientKeys;
}  // namespace vivfarm::proto

namespace vivfarm::launch {

struct FarmProgress {
  std::uint64_t cases_total = 0;
  std::uint64_t done = 0;
  std::uint64_t failed = 0;
  std::uint64_t running = 0;  // leased to a worker
  std::uint32_t workers_alive = 0;
  double results_per_s = 0;  // 1/s: recent rate of recorded outcomes
  double eta_s = -1;         // s; negative when unknown
  bool complete() const { return done + failed >= cases_total; }
};

// Asks the coordinator at `endpoint` (over CURVE with `keys`); an error when it does not answer
// within `timeout`.
Expected<FarmProgress> ask_progress(const std::string& endpoint, std::chrono::milliseconds timeout,
                                    const proto::CurveClientKeys* keys = nullptr);

}  // namespace vivfarm::launch
