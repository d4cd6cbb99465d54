#include "coordinator/coordinator.hpp"

#include <malloc.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include "coordinator/internal/coordinator_impl.hpp"
#include "proto/frame_codec.hpp"

namespace vivfarm::coordinator {

namespace {

constexpr TimeMs kTickMs = 100;  // ms between liveness and heartbeat scans

// Far beyond any run, and far enough from the type's end that now + it cannot overflow.
constexpr TimeMs kUnboundedLeaseMs = std::numeric_limits<TimeMs>::max() / 4;
constexpr double kMaxCaseWallLimitS = 1e9;
// Descriptors kept free for workers and status clients that speak (ConnectionGuard), and
// below how many the coordinator warns that it cannot serve a cluster.
constexpr std::uint64_t kDescriptorReserve = 64;
constexpr std::uint64_t kFewDescriptors = 1024;
// Pending cases a plain study's scheduler pages in at a time, whenever it holds none: more
// than a round of leases to a cluster takes (workers ask up to 1024 cases each, and take
// what they get), few enough to cost a megabyte or two.
constexpr std::size_t kPendingWindow = 4096;

}  // namespace

Coordinator::Impl::Impl(CoordinatorConfig config_in, storage::StudyDb db_in, StudyCatalog catalog_in,
                        CaseScheduler scheduler_in)
    : config(std::move(config_in)),
      db(std::move(db_in)),
      catalog(std::move(catalog_in)),
      scheduler(std::move(scheduler_in)),
      router(context, zmq::socket_type::router) {}

Expected<std::unique_ptr<Coordinator::Impl>> Coordinator::Impl::open_paged(
    const CoordinatorConfig& config, storage::StudyDb db, study::StudyDefinition definition) {
  const std::size_t objectives = definition.objective_names.size();
  auto impl = std::make_unique<Impl>(config, std::move(db),
                                     StudyCatalog::build(definition, {}, config.case_wall_limit_s),
                                     CaseScheduler(config.policy, steady_clock_ms()));
  StudyCatalog* catalog = &impl->catalog;
  impl->stored = std::make_unique<StoredCases>(
      impl->db, std::move(definition),
      [catalog](const storage::CaseRecord& record) { catalog->add_case(record.definition); });
  // Read before the stored leases are voided, so that the scheduler sees which cases were
  // leased (their last lease's outcome never committed) and which were pending after a
  // committed setback (CaseBook::add). What is read is counts, a bit for each final case and
  // the cases stored leased: never the whole study.
  auto study = impl->stored->read_study();
  if (!study) return Error{"coordinator: " + config.db_path + ": " + study.error().message};
  auto reset = impl->db.reset_leases();
  if (!reset) return Error{"coordinator: " + config.db_path + ": " + reset.error().message};
  impl->leases_voided = *reset;
  impl->scheduler.page_from(*impl->stored, std::move(*study), kPendingWindow);
  // The front from every recorded result, a page at a time: only its members are kept.
  auto front = results::rebuild_front(impl->db, objectives);
  if (!front) return Error{"coordinator: " + config.db_path + ": " + front.error().message};
  impl->front = std::move(*front);
  return impl;
}

Expected<std::unique_ptr<Coordinator::Impl>> Coordinator::Impl::open_whole(const CoordinatorConfig& config,
                                                                           storage::StudyDb db) {
  // As open_paged, the snapshot is read before the stored leases are voided.
  auto snapshot = db.load_snapshot();
  if (!snapshot) return Error{"coordinator: " + config.db_path + ": " + snapshot.error().message};
  auto reset = db.reset_leases();
  if (!reset) return Error{"coordinator: " + config.db_path + ": " + reset.error().message};

  StudyCatalog catalog = StudyCatalog::build(snapshot->definition, snapshot->cases, config.case_wall_limit_s);
  CaseScheduler scheduler(config.policy, steady_clock_ms());
  for (const storage::CaseRecord& record : snapshot->cases) {
    scheduler.add_case(record.definition.id, standing_of(record));
  }

  auto impl = std::make_unique<Impl>(config, std::move(db), std::move(catalog), std::move(scheduler));
  impl->leases_voided = *reset;
  impl->front =
      results::rebuild_front(snapshot->cases, snapshot->results, snapshot->definition.objective_names.size());
  auto robust = results::RobustStudy::from_snapshot(*snapshot);
  if (!robust) return Error{"coordinator: " + config.db_path + ": " + robust.error().message};
  impl->robust = std::move(*robust);
  // Killed between a round's last result and its decision: decide now, as then.
  if (impl->robust->decision_due()) {
    if (Status advanced = impl->advance_race(); !advanced) return advanced.error();
  }
  // The snapshot (every case's design, overrides and result, kilobytes a case) is not needed
  // past here; its memory goes back to the system, not only to the allocator, so that the
  // study is served in what the coordinator keeps of each case.
  *snapshot = storage::StudySnapshot{};
  malloc_trim(0);
  return impl;
}

Expected<Coordinator> Coordinator::open(const CoordinatorConfig& config_in) {
  CoordinatorConfig config = config_in;
  if (!(config.case_wall_limit_s >= 0 && config.case_wall_limit_s <= kMaxCaseWallLimitS))
    return Error{"coordinator: the case wall limit must be 0 (none) to 1e9 s"};
  // A lease outlasts the worker's own limit by the grace, so that the worker reports first.
  // Without a limit a lease is taken back only when its worker is lost.
  config.policy.lease_duration_ms =
      config.case_wall_limit_s > 0
          ? static_cast<TimeMs>(std::ceil(config.case_wall_limit_s * 1000.0)) + proto::kLeaseGrace.count()
          : kUnboundedLeaseMs;
  storage::WriterOptions options;
  options.durability = config.durability;
  auto db = storage::StudyDb::open(config.db_path, options);
  if (!db) return Error{"coordinator: " + db.error().message};
  auto definition = db->load_definition();
  if (!definition) return Error{"coordinator: " + config.db_path + ": " + definition.error().message};
  auto opened = definition->robust ? Impl::open_whole(config, std::move(*db))
                                   : Impl::open_paged(config, std::move(*db), std::move(*definition));
  if (!opened) return opened.error();
  std::unique_ptr<Impl> impl = std::move(*opened);
  impl->started = impl->scheduler.now();
  const DescriptorLimit descriptors = raise_descriptor_limit();
  try {
    // A connection that has not finished its ZeroMQ handshake within a peer timeout is closed
    // (libzmq's default waits 30 s), and the guard keeps the last descriptors for peers that
    // speak (connection_guard.hpp).
    impl->router.set(zmq::sockopt::handshake_ivl, static_cast<int>(proto::kPeerTimeout.count()));
    impl->router.set(zmq::sockopt::maxmsgsize, proto::kPeerTransportMaxBytes);
    impl->router.set(zmq::sockopt::linger, 2000);
    impl->router.set(zmq::sockopt::sndhwm, 10000);
    impl->router.set(zmq::sockopt::rcvhwm, proto::kPeerQueueMessages);
    // A whole cluster reconnects at once after a restart; libzmq's default
    // backlog of 100 would make the rest wait for TCP's SYN retries.
    impl->router.set(zmq::sockopt::backlog, 4096);
    if (proto::is_ipv6_endpoint(config.bind)) impl->router.set(zmq::sockopt::ipv6, true);
    if (Status curve = impl->set_up_curve(); !curve) return curve.error();
    if (config.curve_secret_key.empty() && !config.allow_insecure && !loopback_endpoint(config.bind)) {
      return Error{"coordinator: refusing to serve " + config.bind +
                   " in clear text without keys: anyone who reaches it could read the cases and forge "
                   "results. Give --key and --authorized-keys (`vivfarm keys new`), bind a loopback "
                   "address, or --insecure to serve in clear on a network you trust"};
    }
    auto guard = ConnectionGuard::watch(impl->context, impl->router, descriptors.now, kDescriptorReserve,
                                        config.max_connections, config.max_buffered_bytes,
                                        !config.curve_secret_key.empty());
    if (!guard) return guard.error();
    impl->guard = std::move(*guard);
    impl->router.bind(config.bind);
    impl->endpoint = impl->router.get(zmq::sockopt::last_endpoint);
  } catch (const zmq::error_t& e) {
    // ZeroMQ binds to an address or an interface; a host name reads as an unknown interface.
    const std::string hint = e.num() == ENODEV
                                 ? " (a bind takes an IP address, * or an interface name such as "
                                   "eth0, not a host name: e.g. tcp://127.0.0.1:* or tcp://*:5555)"
                                 : "";
    return Error{"coordinator: cannot bind " + config.bind + ": " + e.what() + hint};
  }
  spdlog::log(
      descriptors.now < kFewDescriptors ? spdlog::level::warn : spdlog::level::info,
      "coordinator: {} file descriptors{}; serving {} connections (and {} more for status clients); "
      "a connection that has sent nothing is closed after {} ms, or at once when the last {} are "
      "needed; at most {} MiB held unread for all of them, {} KiB for one",
      descriptors.now,
      descriptors.now > descriptors.before ? " (raised from " + std::to_string(descriptors.before) + ")" : "",
      impl->guard.capacity(), kDescriptorReserve, proto::kPeerTimeout.count(), kDescriptorReserve,
      impl->guard.budget_bytes() >> 20, ConnectionGuard::max_held_per_connection() >> 10);
  const CaseCounts& counts = impl->scheduler.counts();
  spdlog::info(
      "coordinator: study {} ({} cases: {} done, {} failed, {} to run; {} leases voided), "
      "front {} designs",
      config.db_path, counts.total(), counts.done, counts.failed, counts.pending, impl->leases_voided,
      impl->front_size());
  if (config.curve_secret_key.empty()) {
    spdlog::log(loopback_endpoint(config.bind) ? spdlog::level::info : spdlog::level::warn,
                "coordinator: listening on {} in clear text, admitting any peer{}", impl->endpoint,
                loopback_endpoint(config.bind) ? " of this host" : " that reaches it (--insecure)");
  } else {
    spdlog::info("coordinator: listening on {} (CURVE, {} authorized keys)", impl->endpoint,
                 impl->authorized.size());
  }
  return Coordinator(std::move(impl));
}

Coordinator::Coordinator(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Coordinator::Coordinator(Coordinator&&) noexcept = default;
Coordinator& Coordinator::operator=(Coordinator&&) noexcept = default;
Coordinator::~Coordinator() = default;

const std::string& Coordinator::endpoint() const { return impl_->endpoint; }

RejectedFrames Coordinator::rejected() const { return impl_->rejected; }

wire::StatusReply Coordinator::status() { return impl_->status_reply(); }

Status Coordinator::run(const std::atomic<bool>& stop) {
  try {
    while (!stop.load()) {
      if (auto served = impl_->serve_once(static_cast<int>(ConnectionGuard::kHoardCheckMs)); !served)
        return served;
      // A complete study is served a while longer, so that workers away in
      // their reconnect back-off come back, hear it is complete and leave.
      if (impl_->config.exit_when_done && impl_->complete_since >= 0 &&
          impl_->scheduler.now() - impl_->complete_since >= impl_->config.farewell_ms) {
        break;
      }
    }
    // Outcomes received but not yet committed are neither recorded nor
    // acknowledged; their workers re-send them to the next coordinator.
    return ok_status();
  } catch (const std::exception& e) {
    return Error{"coordinator " + impl_->endpoint + ": " + e.what()};
  }
}

Status Coordinator::Impl::serve_once(int poll_timeout_ms) {
  zmq::pollitem_t items[] = {{router.handle(), 0, ZMQ_POLLIN, 0},
                             {guard.events().handle(), 0, ZMQ_POLLIN, 0},
                             {zap.handle(), 0, ZMQ_POLLIN, 0}};
  try {
    zmq::poll(items, zap ? 3 : 2, std::chrono::milliseconds(poll_timeout_ms));
  } catch (const zmq::error_t& e) {
    if (e.num() != EINTR) throw;
    return ok_status();  // a signal: the caller checks its stop flag
  }
  guard.drain(scheduler.now());
  if (const std::size_t closed = guard.shed_if_crowded(scheduler.now()); closed > 0) {
    rejected.silent_connections += closed;
    if (auto left_out = refusal_log.admit("silent")) {
      spdlog::warn(
          "coordinator: {} connections near the descriptor limit ({}); closed {} that had sent nothing "
          "({} so far){}",
          guard.open_connections() + closed, guard.capacity(), closed, rejected.silent_connections,
          RefusalLog::note(*left_out));
    }
  }
  if (const std::size_t closed = guard.shed_beyond_ceiling(scheduler.now()); closed > 0) {
    rejected.connections_beyond_limit += closed;
    if (auto left_out = refusal_log.admit("beyond_limit")) {
      spdlog::warn("coordinator: more than {} connections; closed the {} newest ({} so far){}",
                   guard.ceiling(), closed, rejected.connections_beyond_limit, RefusalLog::note(*left_out));
    }
  }
  if (zap) answer_zap();
  std::size_t handled = 0;
  std::vector<zmq::message_t> frames;
  while (handled < config.max_messages_per_commit) {
    frames.clear();
    std::optional<std::size_t> got;
    try {
      got = zmq::recv_multipart(router, std::back_inserter(frames), zmq::recv_flags::dontwait);
    } catch (const zmq::error_t& e) {
      if (e.num() != EINTR) throw;
      break;
    }
    if (!got) break;
    // ZMQ_SRCFD: the descriptor of the connection the frames came on (-1 for none).
    guard.delivered(zmq_msg_get(frames.back().handle(), ZMQ_SRCFD), frames);
    receive(frames);
    ++handled;
  }
  // After the reading: what a peer keeping the protocol sent is taken by now; what is left
  // is what libzmq holds unread.
  if (const std::size_t closed = guard.shed_hoarders(scheduler.now()); closed > 0) {
    rejected.hoarding_connections += closed;
    if (auto left_out = refusal_log.admit("hoarding")) {
      spdlog::warn(
          "coordinator: closed {} connection(s) for which more was held unread than a peer keeping the "
          "protocol sends ({} KiB for one, {} MiB for all; {} so far){}",
          closed, ConnectionGuard::max_held_per_connection() >> 10, guard.budget_bytes() >> 20,
          rejected.hoarding_connections, RefusalLog::note(*left_out));
    }
  }
  const TimeMs now = scheduler.now();
  if (now >= next_tick) {
    tick();
    next_tick = now + kTickMs;
  }
  for (Assignment& a : scheduler.assign()) {
    const WorkerEntry* worker = scheduler.roster().find(a.worker);
    batch.lease({a.case_id, worker != nullptr ? worker->name : std::string{}, epoch_ms_of(a.deadline)});
    to_send.push_back(std::move(a));
  }
  if (auto committed = commit_and_reply(); !committed) return committed;
  announce_complete_if_done();
  return ok_status();
}

void Coordinator::Impl::tick() {
  const TimeMs now = scheduler.now();
  // Silence is counted in the time this coordinator listened: after a stall (SIGSTOP, swap, a
  // long commit) its workers' heartbeats are still queued, or they are reconnecting.
  if (last_tick > 0 && now - last_tick > proto::kHeartbeatInterval.count()) {
    scheduler.excuse_silence(now - last_tick);
    spdlog::warn(
        "coordinator: did not look at its workers for {} ms; that time is not counted as their silence",
        now - last_tick);
  }
  last_tick = now;
  Expiry expiry = scheduler.expire();
  for (const WorkerId& id : expiry.dropped) {
    last_sent.erase(id);
    told_complete.erase(id);
  }
  if (!expiry.dropped.empty()) {
    // Once the study is complete, workers leaving is what is expected.
    spdlog::log(scheduler.complete() ? spdlog::level::info : spdlog::level::warn,
                "coordinator: dropped {} silent worker(s) (nothing heard for {} ms)", expiry.dropped.size(),
                config.policy.peer_timeout_ms);
  }
  for (const CaseSetback& setback : expiry.setbacks) {
    const std::string why = !setback.charged ? "worker " + setback.worker_name +
                                                   " fell silent before it began to run it (not charged)"
                            : setback.kind == FailureKind::WorkerLost
                                ? "worker " + setback.worker_name + " fell silent while running it"
                                : "lease ran out on worker " + setback.worker_name + " after " +
                                      std::to_string(config.policy.lease_duration_ms) + " ms";
    add_setback(setback, why);
  }
  for (const auto& [kind, left_out] : refusal_log.overdue())
    spdlog::warn("coordinator: {} more '{}' lines like the last one in the last second not logged", left_out,
                 kind);
  // Heartbeats to workers that have been sent nothing for an interval.
  wire::Envelope heartbeat = proto::make_envelope();
  heartbeat.mutable_heartbeat();
  const TimeMs interval = proto::kHeartbeatInterval.count();
  for (const WorkerId& id : scheduler.roster().ids()) {
    auto it = last_sent.find(id);
    if (it == last_sent.end() || now - it->second >= interval) send(id, heartbeat);
  }
}

std::int64_t Coordinator::Impl::epoch_ms_of(TimeMs deadline) const {
  const auto epoch_now = std::chrono::duration_cast<std::chrono::milliseconds>(
                             std::chrono::system_clock::now().time_since_epoch())
                             .count();
  return epoch_now + (deadline - scheduler.now());
}

}  // namespace vivfarm::coordinator
