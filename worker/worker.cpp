#include "worker/worker.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <random>
#include <thread>
#include <utility>

#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "worker/internal/worker_impl.hpp"

namespace vivfarm::worker {

namespace {

std::string default_name() {
  char host[256] = {0};
  if (gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
  return std::string(host[0] != '\0' ? host : "worker") + ":" + std::to_string(getpid());
}

constexpr auto kPollSlice = std::chrono::milliseconds(100);

}  // namespace

std::string outcome_key(const std::string& study_key, std::int64_t case_id, std::uint32_t attempt) {
  return study_key + "/" + std::to_string(case_id) + "/" + std::to_string(attempt);
}

Worker::Impl::Impl(WorkerConfig config_in)
    : config(std::move(config_in)),
      wake(context, zmq::socket_type::pull),
      backoff(proto::kReconnectBackoffMin, proto::kReconnectBackoffMax) {
  std::random_device entropy;
  while (instance == 0) instance = (std::uint64_t{entropy()} << 32) ^ entropy();
}

Expected<Worker> Worker::create(WorkerConfig config) {
  if (config.connect.empty()) return Error{"worker: no coordinator endpoint given"};
  if (config.jobs < 1) return Error{"worker: --jobs must be at least 1"};
  if (config.prefetch < 0) return Error{"worker: prefetch must not be negative"};
  if (config.name.empty()) config.name = default_name();
  if (!config.runner) config.runner = solver_case_runner();
  auto impl = std::make_unique<Impl>(std::move(config));
  impl->slots = impl->config.jobs + impl->config.prefetch;
  try {
    impl->wake_endpoint =
        "inproc://vivfarm-worker-wake-" + std::to_string(reinterpret_cast<std::uintptr_t>(impl.get()));
    impl->wake.bind(impl->wake_endpoint);
    impl->pool = std::make_unique<SolverPool>(impl->config.jobs, impl->config.runner, impl->context,
                                              impl->wake_endpoint);
  } catch (const zmq::error_t& e) {
    return Error{"worker: cannot set up its solver threads: " + std::string(e.what())};
  }
  return Worker(std::move(impl));
}

Worker::Worker(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Worker::Worker(Worker&&) noexcept = default;
Worker& Worker::operator=(Worker&&) noexcept = default;
Worker::~Worker() {
  if (impl_ && impl_->pool) impl_->pool->stop();
}

const WorkerCounters& Worker::counters() const { return impl_->counters; }
const std::string& Worker::name() const { return impl_->config.name; }

void Worker::Impl::open_session() {
  dealer = std::make_unique<zmq::socket_t>(context, zmq::socket_type::dealer);
  // Nothing queued for a vanished coordinator outlives its socket: what
  // matters is re-sent from the outbox by the next session.
  dealer->set(zmq::sockopt::linger, 0);
  dealer->set(zmq::sockopt::maxmsgsize, proto::kTransportMaxMessageBytes);
  if (proto::is_ipv6_endpoint(config.connect)) dealer->set(zmq::sockopt::ipv6, true);
  if (!proto::apply_curve_client(dealer->handle(), config.curve)) throw zmq::error_t();
  dealer->connect(config.connect);
  last_heard = std::chrono::steady_clock::now();
  announce();
}

void Worker::Impl::announce() {
  wire::Envelope ready = proto::make_envelope();
  ready.mutable_ready()->set_worker_name(config.name);
  ready.mutable_ready()->set_jobs(static_cast<std::uint32_t>(config.jobs));
  ready.mutable_ready()->set_credit(static_cast<std::uint32_t>(std::max(0, slots - held)));
  ready.mutable_ready()->set_token(config.token);
  ready.mutable_ready()->set_instance(instance);
  send(ready);
  // A coordinator that did not keep this worker's cases across the reconnect ignores these.
  for (const auto& [key, header] : running) send_started(header);
  last_ready = std::chrono::steady_clock::now();
  for (auto& [key, entry] : outbox) {
    wire::Envelope again = proto::make_envelope();
    *again.mutable_outcome() = entry.outcome;
    send(again);
    entry.sent = last_ready;
  }
  for (const auto& [hash, cases] : awaiting) {
    wire::Envelope request = proto::make_envelope();
    request.mutable_text_request()->set_hash(hash);
    send(request);
  }
  spdlog::info("worker {}: ready on {} ({} jobs, {} free, {} outcomes to re-send)", config.name,
               config.connect, config.jobs, std::max(0, slots - held), outbox.size());
}

void Worker::Impl::send(wire::Envelope& envelope) {
  if (!dealer) return;  // between sessions; the outbox keeps what matters
  const std::string payload = proto::encode_frame(envelope);
  // Never block the loop: past the high-water mark a message is dropped, and
  // anything that must arrive is re-sent by the next session.
  (void)dealer->send(zmq::buffer(payload), zmq::send_flags::dontwait);
  last_sent = std::chrono::steady_clock::now();
}

void Worker::Impl::wait_backoff(const std::atomic<bool>& stop) {
  const auto delay = backoff.next();
  spdlog::warn("worker {}: nothing from the coordinator at {} for {} ms; reconnecting in {} ms", config.name,
               config.connect, proto::kPeerTimeout.count(), delay.count());
  dealer.reset();
  ++counters.reconnects;
  const auto until = std::chrono::steady_clock::now() + delay;
  while (!stop.load() && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(
        std::min<std::chrono::steady_clock::duration>(kPollSlice, until - std::chrono::steady_clock::now()));
    collect();  // no session: started cases are told with the next Ready
  }
}

Status Worker::run(const std::atomic<bool>& stop) {
  Impl& w = *impl_;
  try {
    w.open_session();
    std::vector<zmq::message_t> frames;
    while (!stop.load() && !w.fatal && !(w.config.until_done && w.complete)) {
      zmq::pollitem_t items[] = {{w.dealer->handle(), 0, ZMQ_POLLIN, 0}, {w.wake.handle(), 0, ZMQ_POLLIN, 0}};
      try {
        zmq::poll(items, 2, kPollSlice);
      } catch (const zmq::error_t& e) {
        if (e.num() != EINTR) throw;
        continue;
      }
      zmq::message_t signal;
      while (w.wake.recv(signal, zmq::recv_flags::dontwait)) {
      }
      w.collect();
      zmq::message_t frame;
      while (w.dealer->recv(frame, zmq::recv_flags::dontwait)) {
        // A DEALER from a ROUTER sees payload frames only; a multi-frame
        // message is a protocol error and each part is refused alone.
        w.on_frame(frame);
        if (w.fatal) break;
      }
      const auto now = std::chrono::steady_clock::now();
      if (now - w.last_sent >= proto::kHeartbeatInterval) {
        wire::Envelope heartbeat = proto::make_envelope();
        heartbeat.mutable_heartbeat();
        w.send(heartbeat);
      }
      w.resend_unacknowledged(now);
      if (now - w.last_heard > proto::kPeerTimeout) {
        w.wait_backoff(stop);
        if (!stop.load()) w.open_session();
      }
    }
    w.pool->stop();
    w.dealer.reset();
    if (w.fatal) return *w.fatal;
    spdlog::info("worker {}: stopping ({} cases received, {} ok, {} diverged, {} other failures)",
                 w.config.name, w.counters.cases_received, w.counters.ok, w.counters.diverged,
                 w.counters.other_failures);
    return ok_status();
  } catch (const std::exception& e) {
    w.pool->stop();
    return Error{"worker " + w.config.name + " (" + w.config.connect + "): " + e.what()};
  }
}

}  // namespace vivfarm::worker
