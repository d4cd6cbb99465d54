// The worker's solver threads. The main thread submits cases and collects
// outcomes; each finished case also wakes the main thread's poll through an
// inproc ZeroMQ socket, so an outcome leaves as soon as it exists.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <zmq.hpp>

#include "worker/case_runner.hpp"

namespace vivfarm::worker {

struct SolverJob {
  CaseInput input;
  wire::CaseOutcome header;  // study_key, case_id, attempt, worker_name: copied into the outcome
  std::chrono::steady_clock::time_point arrived;
};

class SolverPool {
 public:
  // `wake_endpoint` is an inproc endpoint the main thread has bound a PULL to.
  SolverPool(int threads, CaseRunner runner, zmq::context_t& context, std::string wake_endpoint);
  ~SolverPool();
  SolverPool(const SolverPool&) = delete;
  SolverPool& operator=(const SolverPool&) = delete;

  void submit(SolverJob job);
  std::vector<wire::CaseOutcome> take_finished();
  // The headers (study_key, case_id, attempt) of the jobs a thread took up since the last call.
  std::vector<wire::CaseOutcome> take_started();
  // Cancels running cases, drops queued ones and joins the threads.
  void stop();

 private:
  void serve(int index);

  CaseRunner runner_;
  zmq::context_t& context_;
  std::string wake_endpoint_;
  std::atomic<bool> cancel_{false};
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<SolverJob> queue_;
  std::vector<wire::CaseOutcome> finished_;
  std::vector<wire::CaseOutcome> started_;
  std::vector<std::thread> threads_;
};

}  // namespace vivfarm::worker
