// What a worker does with each message from its coordinator.
#include <spdlog/spdlog.h>

#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"
#include "study/settings_codec.hpp"
#include "worker/internal/worker_impl.hpp"

namespace vivfarm::worker {

namespace {

// An outcome not acknowledged for this long is sent again (the coordinator
// ignores a duplicate): a message lost without the connection dropping
// would otherwise wait for the next reconnect.
constexpr auto kAckTimeout = proto::kHeartbeatInterval * 20;

}  // namespace

void Worker::Impl::on_frame(const zmq::message_t& frame) {
  const proto::DecodedFrame decoded =
      proto::decode_frame(std::string_view(static_cast<const char*>(frame.data()), frame.size()));
  if (!decoded.ok()) {
    ++counters.refused_frames;
    const proto::FrameRejection& why = *decoded.rejection;
    if (why.fault == proto::FrameFault::WrongVersion) {
      fatal = Error{"worker " + config.name + ": the coordinator at " + config.connect +
                    " speaks another protocol: " + why.message};
      spdlog::error("{}", fatal->message);
      return;
    }
    spdlog::warn("worker {}: ignored a frame from the coordinator ({}): {}", config.name,
                 proto::to_string(why.fault), why.message);
    return;
  }
  const wire::Envelope& envelope = decoded.envelope;
  const auto now = std::chrono::steady_clock::now();
  last_heard = now;
  backoff.reset();
  switch (envelope.body_case()) {
    case wire::Envelope::kHeartbeat:
      return;
    case wire::Envelope::kAssignment:
      on_assignment(envelope.assignment(), now);
      return;
    case wire::Envelope::kAck: {
      const wire::OutcomeAck& ack = envelope.ack();
      outbox.erase(outcome_key(ack.study_key(), ack.case_id(), ack.attempt()));
      return;
    }
    case wire::Envelope::kTextReply:
      on_text(envelope.text_reply());
      return;
    case wire::Envelope::kRejoin:
      // A burst of Rejoins (one per message the coordinator did not place)
      // gets one Ready: a second would announce credit already spent.
      if (now - last_ready >= proto::kHeartbeatInterval) {
        spdlog::info("worker {}: the coordinator does not know this worker; announcing again", config.name);
        announce();
      }
      return;
    case wire::Envelope::kStudyComplete:
      if (!complete) {
        spdlog::info("worker {}: the coordinator reports the study complete", config.name);
      }
      complete = true;
      return;
    case wire::Envelope::kRefusal: {
      const wire::Refusal& refusal = envelope.refusal();
      if (refusal.reason() == wire::REFUSAL_WRONG_VERSION) {
        fatal =
            Error{"worker " + config.name + ": the coordinator at " + config.connect +
                  " refused this worker (protocol version " + std::to_string(proto::kProtocolVersion) +
                  "; it speaks " + std::to_string(refusal.supported_version()) + "): " + refusal.message()};
        spdlog::error("{}", fatal->message);
        return;
      }
      if (refusal.reason() == wire::REFUSAL_UNAUTHORIZED) {
        fatal = Error{"worker " + config.name + ": the coordinator at " + config.connect +
                      " refused this worker: " + refusal.message()};
        spdlog::error("{}", fatal->message);
        return;
      }
      spdlog::warn("worker {}: the coordinator refused a message: {}", config.name, refusal.message());
      return;
    }
    default:
      ++counters.refused_frames;
      spdlog::warn("worker {}: ignored an unexpected '{}' message", config.name, proto::body_name(envelope));
      return;
  }
}

void Worker::Impl::on_assignment(const wire::CaseAssignment& assignment, SteadyTime arrived) {
  ++counters.cases_received;
  ++held;
  dispatch_or_wait(assignment, arrived);
}

void Worker::Impl::dispatch_or_wait(wire::CaseAssignment assignment, SteadyTime arrived) {
  for (const std::string* hash : {&assignment.deck_hash(), &assignment.current_hash()}) {
    if (texts.has(*hash)) continue;
    auto [slot, first] = awaiting.try_emplace(*hash);
    if (first) {
      wire::Envelope request = proto::make_envelope();
      request.mutable_text_request()->set_hash(*hash);
      send(request);
    }
    slot->second.push_back({std::move(assignment), arrived});
    return;
  }
  const std::string label = "case " + std::to_string(assignment.case_id()) + " (attempt " +
                            std::to_string(assignment.attempt()) + ")";
  wire::CaseOutcome header;
  header.set_study_key(assignment.study_key());
  header.set_case_id(assignment.case_id());
  header.set_attempt(assignment.attempt());
  header.set_worker_name(config.name);

  auto deck = texts.deck(assignment.deck_hash());
  auto current = texts.current(assignment.current_hash(), assignment.current_kind());
  auto settings = study::settings_from_json(assignment.settings_json());
  if (!deck || !current || !settings) {
    header.set_kind(wire::OUTCOME_INVALID);
    header.set_message(label + ": " +
                       (!deck      ? deck.error().message
                        : !current ? current.error().message
                                   : settings.error().message));
    finish(std::move(header));
    return;
  }
  SolverJob job;
  job.header = std::move(header);
  job.arrived = arrived;
  job.input.case_id = assignment.case_id();
  job.input.deck = *deck;
  job.input.current = *current;
  for (const wire::Override& o : assignment.overrides()) {
    job.input.overrides.emplace_back(o.path(), o.value());
  }
  job.input.settings = study::run_settings(*settings);
  job.input.wall_limit_s = assignment.wall_limit_s();
  job.input.context = label;
  pool->submit(std::move(job));
}

void Worker::Impl::on_text(const wire::TextReply& reply) {
  auto node = awaiting.extract(reply.hash());
  if (node.empty()) return;  // already answered
  std::vector<Waiting> cases = std::move(node.mapped());
  if (!reply.found() || !texts.store(reply.hash(), reply.text())) {
    // Not this coordinator's study (it was restarted on another one), or a
    // corrupted text: these cases cannot run here. Their slots are free again.
    spdlog::warn("worker {}: text {} {}; dropping {} case(s)", config.name, reply.hash(),
                 reply.found() ? "does not match its hash" : "is unknown to the coordinator", cases.size());
    held -= static_cast<int>(cases.size());
    wire::Envelope credit = proto::make_envelope();
    credit.mutable_credit()->set_cases(static_cast<std::uint32_t>(cases.size()));
    send(credit);
    return;
  }
  for (Waiting& w : cases) dispatch_or_wait(std::move(w.assignment), w.arrived);
}

void Worker::Impl::collect() {
  for (wire::CaseOutcome& outcome : pool->take_finished()) finish(std::move(outcome));
  for (wire::CaseOutcome& header : pool->take_started()) {
    const std::string key = outcome_key(header.study_key(), header.case_id(), header.attempt());
    if (outbox.count(key) != 0) continue;  // already finished
    send_started(header);
    running[key] = std::move(header);
  }
}

void Worker::Impl::send_started(const wire::CaseOutcome& header) {
  wire::Envelope envelope = proto::make_envelope();
  wire::CaseStarted* started = envelope.mutable_started();
  started->set_study_key(header.study_key());
  started->set_case_id(header.case_id());
  started->set_attempt(header.attempt());
  send(envelope);
}

void Worker::Impl::finish(wire::CaseOutcome outcome) {
  --held;
  switch (outcome.kind()) {
    case wire::OUTCOME_OK:
      ++counters.ok;
      break;
    case wire::OUTCOME_DIVERGED:
      ++counters.diverged;
      break;
    default:
      ++counters.other_failures;
      break;
  }
  if (outcome.kind() != wire::OUTCOME_OK) {
    spdlog::info("worker {}: case {} {}: {}", config.name, outcome.case_id(),
                 wire::OutcomeKind_Name(outcome.kind()), outcome.message());
  }
  const auto now = std::chrono::steady_clock::now();
  const std::string key = outcome_key(outcome.study_key(), outcome.case_id(), outcome.attempt());
  running.erase(key);
  outcome.set_credit(0);
  auto& entry = outbox[key];
  entry.outcome = outcome;
  entry.sent = now;
  if (dealer) {
    outcome.set_credit(1);
    wire::Envelope envelope = proto::make_envelope();
    *envelope.mutable_outcome() = std::move(outcome);
    send(envelope);
    ++counters.outcomes_sent;
  }
}

void Worker::Impl::resend_unacknowledged(SteadyTime now) {
  for (auto& [key, entry] : outbox) {
    if (now - entry.sent < kAckTimeout) continue;
    wire::Envelope again = proto::make_envelope();
    *again.mutable_outcome() = entry.outcome;
    send(again);
    entry.sent = now;
  }
}

}  // namespace vivfarm::worker
