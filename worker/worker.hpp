// A worker: connects a DEALER to a coordinator, announces its capacity, runs
// the cases it is given on its solver threads and returns their outcomes.
// Stateless: it never touches the database, and survives the coordinator
// going away (it reconnects with back-off and re-sends what is not yet
// acknowledged). docs/protocol.md.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "base/expected.hpp"
#include "proto/curve_keys.hpp"
#include "worker/case_runner.hpp"

namespace vivfarm::worker {

struct WorkerConfig {
  std::string connect;           // coordinator endpoint, tcp://HOST:PORT
  int jobs = 1;                  // solver threads
  int prefetch = 1;              // cases held beyond `jobs`, so no thread waits a round trip
  std::string name;              // in logs and the database; "" = host:pid
  bool until_done = false;       // return from run() when the coordinator says the study is complete
  CaseRunner runner;             // empty = solver_case_runner()
  std::string token;             // the coordinator's shared secret, when it has one
  proto::CurveClientKeys curve;  // the coordinator's public key and this worker's key pair; empty = clear
};

struct WorkerCounters {
  std::uint64_t cases_received = 0;
  std::uint64_t outcomes_sent = 0;  // first sends, not re-sends
  std::uint64_t ok = 0;
  std::uint64_t diverged = 0;
  std::uint64_t other_failures = 0;
  std::uint64_t reconnects = 0;      // sockets recreated after the coordinator fell silent
  std::uint64_t refused_frames = 0;  // frames from the coordinator this worker could not use
};

class Worker {
 public:
  static Expected<Worker> create(WorkerConfig config);

  Worker(Worker&&) noexcept;
  Worker& operator=(Worker&&) noexcept;
  ~Worker();

  // Serves until `stop` is set or, with until_done, the study is complete.
  // Returns an error when the coordinator refuses this worker's protocol
  // version (the message says which versions), or on a transport failure.
  Status run(const std::atomic<bool>& stop);

  const WorkerCounters& counters() const;
  const std::string& name() const;

 private:
  struct Impl;
  explicit Worker(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace vivfarm::worker
