#include "worker/internal/solver_pool.hpp"

#include <algorithm>
#include <utility>

namespace vivfarm::worker {

SolverPool::SolverPool(int threads, CaseRunner runner, zmq::context_t& context, std::string wake_endpoint)
    : runner_(std::move(runner)), context_(context), wake_endpoint_(std::move(wake_endpoint)) {
  for (int i = 0; i < threads; ++i) threads_.emplace_back([this, i] { serve(i); });
}

SolverPool::~SolverPool() { stop(); }

void SolverPool::submit(SolverJob job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    queue_.push_back(std::move(job));
  }
  ready_.notify_one();
}

std::vector<wire::CaseOutcome> SolverPool::take_finished() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<wire::CaseOutcome> out;
  out.swap(finished_);
  return out;
}

std::vector<wire::CaseOutcome> SolverPool::take_started() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<wire::CaseOutcome> out;
  out.swap(started_);
  return out;
}

void SolverPool::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_.store(true);
    queue_.clear();
  }
  ready_.notify_all();
  for (std::thread& t : threads_) {
    if (t.joinable()) t.join();
  }
  threads_.clear();
}

void SolverPool::serve(int /*index*/) {
  // Each thread has its own socket: a ZeroMQ socket belongs to one thread.
  zmq::socket_t wake(context_, zmq::socket_type::push);
  wake.set(zmq::sockopt::linger, 0);
  wake.connect(wake_endpoint_);
  for (;;) {
    SolverJob job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [this] { return cancel_.load() || !queue_.empty(); });
      if (cancel_.load()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      started_.push_back(job.header);
    }
    wake.send(zmq::str_buffer("."), zmq::send_flags::dontwait);
    const auto started = std::chrono::steady_clock::now();
    const double queued_s = std::chrono::duration<double>(started - job.arrived).count();
    // The coordinator's lease runs from the assignment, so time spent queued
    // here counts against the case's wall limit.
    if (job.input.wall_limit_s > 0) {
      job.input.wall_limit_s = std::max(job.input.wall_limit_s - queued_s, 1e-3);
    }
    wire::CaseOutcome outcome = runner_(job.input, cancel_);
    if (cancel_.load()) return;  // the coordinator takes the lease back
    outcome.set_study_key(job.header.study_key());
    outcome.set_case_id(job.header.case_id());
    outcome.set_attempt(job.header.attempt());
    outcome.set_worker_name(job.header.worker_name());
    outcome.set_queued_s(queued_s);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      finished_.push_back(std::move(outcome));
    }
    wake.send(zmq::str_buffer("."), zmq::send_flags::dontwait);
  }
}

}  // namespace vivfarm::worker
