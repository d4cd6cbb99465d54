// What the coordinator does with each message it receives. Nothing a peer
// sends can crash it: frames are decoded defensively, refused frames are
// counted, and outcomes only ever reach the database through the scheduler.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "coordinator/internal/coordinator_impl.hpp"
#include "proto/frame_codec.hpp"

namespace vivfarm::coordinator {

namespace {

// Bounds on what a peer may announce, so a hostile Ready cannot make the
// coordinator queue unbounded work for one connection.
constexpr std::uint32_t kMaxJobs = 4096;
constexpr std::uint32_t kMaxCredit = 1024;
// Peer text kept: a worker's name (logs, the database), and a failure's message.
constexpr std::size_t kMaxPeerName = 128;
constexpr std::size_t kMaxPeerMessage = 1024;
// Ready lines logged in any one second (a cluster's workers join at once).
constexpr int kReadyLinesPerSecond = 50;

std::optional<FailureKind> failure_of(const wire::CaseOutcome& outcome) {
  switch (outcome.kind()) {
    case wire::OUTCOME_OK:
      return std::nullopt;
    case wire::OUTCOME_DIVERGED:
      return FailureKind::Diverged;
    case wire::OUTCOME_INVALID:
      return FailureKind::Invalid;
    case wire::OUTCOME_TIMEOUT:
      return FailureKind::Timeout;
    default:
      return FailureKind::Error;
  }
}

// What a result may hold: beyond these no run of a cable gives, and a front over them (each
// objective over the baseline's, in %) would overflow.
constexpr double kMaxEnergyJ = 1e30;  // J, |E_VIV| and |E_drag|
constexpr double kMaxP2PM = 1e6;      // m

// Why a result cannot be stored ("" when it can): metrics finite and within bounds, one P2P
// per sensor of the study, none negative; the solver's step and wall time finite.
std::string invalid_result(const wire::CaseOutcome& outcome, std::size_t sensors) {
  const wire::Metrics& m = outcome.metrics();
  const auto bad_energy = [](double v) { return !std::isfinite(v) || std::fabs(v) > kMaxEnergyJ; };
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  if (bad_energy(m.e_viv())) return "E_VIV of " + number(m.e_viv()) + " J";
  if (bad_energy(m.e_drag())) return "E_drag of " + number(m.e_drag()) + " J";
  if (static_cast<std::size_t>(m.p2p_size()) != sensors)
    return std::to_string(m.p2p_size()) + " P2P values for the study's " + std::to_string(sensors) +
           " sensors";
  for (int k = 0; k < m.p2p_size(); ++k) {
    const double p = m.p2p(k);
    if (!std::isfinite(p) || p < 0 || p > kMaxP2PM)
      return "P2P" + std::to_string(k + 1) + " of " + number(p) +
             " m (a peak-to-peak is finite and not negative)";
  }
  if (!std::isfinite(outcome.stats().dt()) || outcome.stats().dt() < 0)
    return "a step of " + number(outcome.stats().dt()) + " s";
  if (!std::isfinite(outcome.wall_s()) || outcome.wall_s() < 0)
    return "a wall time of " + number(outcome.wall_s()) + " s";
  return {};
}

// Compares two secrets in a time that does not depend on where they first differ.
bool same_secret(const std::string& given, const std::string& expected) {
  unsigned char diff = given.size() == expected.size() ? 0 : 1;
  for (std::size_t i = 0; i < given.size(); ++i)
    diff |= static_cast<unsigned char>(given[i] ^ expected[i % std::max<std::size_t>(expected.size(), 1)]);
  return diff == 0;
}

}  // namespace

void Coordinator::Impl::send(const WorkerId& peer, wire::Envelope& envelope) {
  const std::string payload = proto::encode_frame(envelope);
  // Without ZMQ_ROUTER_MANDATORY a message to a peer that has gone is
  // dropped, which is what we want: its cases come back by the heartbeat rule.
  router.send(zmq::buffer(peer), zmq::send_flags::sndmore);
  router.send(zmq::buffer(payload), zmq::send_flags::none);
  if (scheduler.knows(peer)) last_sent[peer] = scheduler.now();
}

void Coordinator::Impl::refuse(const WorkerId& peer, wire::RefusalReason reason, const std::string& why) {
  wire::Envelope envelope = proto::make_envelope();
  wire::Refusal* refusal = envelope.mutable_refusal();
  refusal->set_reason(reason);
  refusal->set_message(why);
  refusal->set_supported_version(proto::kProtocolVersion);
  send(peer, envelope);
}

void Coordinator::Impl::receive(std::vector<zmq::message_t>& frames) {
  if (frames.empty()) return;
  WorkerId peer(static_cast<const char*>(frames[0].data()), frames[0].size());
  if (frames.size() != 2) {
    ++rejected.malformed;
    if (auto left_out = refusal_log.admit("frames"))
      spdlog::warn(
          "coordinator: refused a message of {} payload frames (one expected; {} malformed so far){}",
          frames.size() - 1, rejected.malformed, RefusalLog::note(*left_out));
    refuse(peer, wire::REFUSAL_MALFORMED, "expected exactly one payload frame");
    return;
  }
  const proto::DecodedFrame decoded =
      proto::decode_frame(std::string_view(static_cast<const char*>(frames[1].data()), frames[1].size()),
                          proto::kMaxPeerFrameBytes);
  if (!decoded.ok()) {
    const proto::FrameRejection& why = *decoded.rejection;
    wire::RefusalReason reason = wire::REFUSAL_MALFORMED;
    switch (why.fault) {
      case proto::FrameFault::Malformed:
        ++rejected.malformed;
        break;
      case proto::FrameFault::Oversized:
        ++rejected.oversized;
        reason = wire::REFUSAL_OVERSIZED;
        break;
      case proto::FrameFault::WrongVersion:
        ++rejected.wrong_version;
        reason = wire::REFUSAL_WRONG_VERSION;
        break;
    }
    if (auto left_out = refusal_log.admit(proto::to_string(why.fault)))
      spdlog::warn("coordinator: refused a frame ({}): {} ({} refused so far){}", proto::to_string(why.fault),
                   why.message, rejected.total(), RefusalLog::note(*left_out));
    refuse(peer, reason, why.message);
    return;
  }
  handle(peer, decoded.envelope);
}

void Coordinator::Impl::handle(const WorkerId& peer, const wire::Envelope& envelope) {
  const bool known = scheduler.knows(peer);
  if (known) scheduler.heard_from(peer);
  // With a token, work is taken only from peers whose Ready carried it: any other is asked to
  // rejoin (a worker of this study then sends Ready, with the token, and re-sends its outbox).
  const bool work = envelope.has_outcome() || envelope.has_credit() || envelope.has_text_request() ||
                    envelope.has_started();
  if (!config.token.empty() && !known && work) {
    // Not counted: a worker of this study meets it after every coordinator restart.
    wire::Envelope rejoin = proto::make_envelope();
    rejoin.mutable_rejoin();
    send(peer, rejoin);
    return;
  }
  switch (envelope.body_case()) {
    case wire::Envelope::kReady: {
      const wire::Ready& ready = envelope.ready();
      if (!config.token.empty() && !same_secret(ready.token(), config.token)) {
        ++rejected.unauthorized;
        // The peer's name cut and made printable: a stranger sending Ready after Ready must
        // not fill the disk the database is on.
        if (auto left_out = refusal_log.admit("token")) {
          spdlog::warn("coordinator: refused a worker ('{}'): {} token ({} refused so far){}",
                       printable(ready.worker_name()), ready.token().empty() ? "no" : "a wrong",
                       rejected.unauthorized, RefusalLog::note(*left_out));
        }
        refuse(peer, wire::REFUSAL_UNAUTHORIZED,
               ready.token().empty()
                   ? "this coordinator needs the study's token (VIVFARM_TOKEN or --token-file)"
                   : "wrong token for this coordinator");
        return;
      }
      const int jobs = static_cast<int>(std::min(ready.jobs(), kMaxJobs));
      const int credit = static_cast<int>(std::min(ready.credit(), kMaxCredit));
      const std::string name = printable(ready.worker_name(), kMaxPeerName);
      const std::size_t moved = scheduler.worker_ready(peer, name, jobs, credit, ready.instance());
      // A whole cluster joins at once; a peer sending Ready after Ready must not flood the log.
      if (auto left_out = refusal_log.admit("ready", kReadyLinesPerSecond)) {
        spdlog::info(
            "coordinator: worker {} ready ({} jobs, {} free{}){}", name, jobs, credit,
            moved > 0 ? ", " + std::to_string(moved) + " cases kept from its previous connection" : "",
            *left_out > 0 ? " (" + std::to_string(*left_out) + " more Readies in the last second not logged)"
                          : "");
      }
      told_complete.erase(peer);
      return;
    }
    case wire::Envelope::kHeartbeat:
    case wire::Envelope::kCredit: {
      if (!known) {
        wire::Envelope rejoin = proto::make_envelope();
        rejoin.mutable_rejoin();
        send(peer, rejoin);
        return;
      }
      if (envelope.has_credit()) {
        scheduler.add_credit(peer, static_cast<int>(std::min(envelope.credit().cases(), kMaxCredit)));
      }
      return;
    }
    case wire::Envelope::kOutcome:
      handle_outcome(peer, envelope.outcome());
      return;
    case wire::Envelope::kStarted:
      // Only the holder of that lease marks it started; anything else changes nothing.
      if (known && envelope.started().study_key() == catalog.study_key())
        scheduler.case_started(peer, envelope.started().case_id(), envelope.started().attempt());
      return;
    case wire::Envelope::kTextRequest: {
      wire::Envelope reply = proto::make_envelope();
      wire::TextReply* text = reply.mutable_text_reply();
      text->set_hash(envelope.text_request().hash());
      const std::string* found = catalog.text(envelope.text_request().hash());
      text->set_found(found != nullptr);
      if (found != nullptr) text->set_text(*found);
      send(peer, reply);
      return;
    }
    case wire::Envelope::kStatusRequest: {
      wire::Envelope reply = proto::make_envelope();
      *reply.mutable_status_reply() = status_reply();
      send(peer, reply);
      return;
    }
    default:
      ++rejected.unexpected;
      if (auto left_out = refusal_log.admit("unexpected"))
        spdlog::warn("coordinator: refused an unexpected '{}' message ({} so far){}",
                     proto::body_name(envelope), rejected.unexpected, RefusalLog::note(*left_out));
      refuse(peer, wire::REFUSAL_UNEXPECTED,
             "a coordinator does not accept '" + proto::body_name(envelope) + "' messages");
      return;
  }
}

void Coordinator::Impl::handle_outcome(const WorkerId& peer, const wire::CaseOutcome& outcome) {
  const bool known = scheduler.knows(peer);
  const int credit = static_cast<int>(std::min(outcome.credit(), kMaxCredit));
  if (!known) {
    // Its slot is counted again when it answers the Rejoin with Ready.
    wire::Envelope rejoin = proto::make_envelope();
    rejoin.mutable_rejoin();
    send(peer, rejoin);
  }
  acks.push_back({peer, outcome.study_key(), outcome.case_id(), outcome.attempt()});
  if (outcome.study_key() != catalog.study_key()) {
    if (known) scheduler.add_credit(peer, credit);
    ++duplicates;
    spdlog::debug("coordinator: outcome for case {} of another study ignored", outcome.case_id());
    return;
  }
  std::optional<FailureKind> failure = failure_of(outcome);
  std::string why = printable(outcome.message(), kMaxPeerMessage);
  // A result is checked before it can be recorded (a first result is final): what no run
  // can give is refused, and the case goes back to the queue as an error of its holder.
  std::string invalid;
  if (!failure) invalid = invalid_result(outcome, catalog.sensors());
  const WorkerEntry* worker = scheduler.roster().find(peer);
  // The name the peer announced (made printable and cut when it did), never the outcome's own.
  const std::string worker_name = worker != nullptr ? worker->name : std::string{};
  const OutcomeDecision decision = scheduler.on_outcome(
      peer, outcome.case_id(), invalid.empty() ? failure : FailureKind::Error, outcome.attempt());
  // A refused outcome gives back no credit either: it frees no slot this coordinator gave.
  if (known && !decision.not_held) scheduler.add_credit(peer, credit);
  if (decision.not_held) {
    ++rejected.outcomes_not_held;
    if (auto left_out = refusal_log.admit("not held")) {
      spdlog::warn(
          "coordinator: refused an outcome for case {} (attempt {}) from '{}': it does not hold "
          "that lease ({} refused so far){}",
          outcome.case_id(), outcome.attempt(), worker != nullptr ? worker_name : "an unknown peer",
          rejected.outcomes_not_held, RefusalLog::note(*left_out));
    }
    return;
  }
  if (!invalid.empty() && decision.verdict != OutcomeDecision::Verdict::Ignore) {
    ++rejected.outcomes_invalid;
    why = "refused result: " + invalid;
    if (auto left_out = refusal_log.admit("invalid")) {
      spdlog::warn("coordinator: refused a result for case {} from {}: {} ({} refused so far){}",
                   outcome.case_id(), worker_name, invalid, rejected.outcomes_invalid,
                   RefusalLog::note(*left_out));
    }
  }
  const bool final_outcome = decision.verdict == OutcomeDecision::Verdict::Record ||
                             (decision.verdict == OutcomeDecision::Verdict::Setback &&
                              decision.setback.action == FailureAction::Fail);
  if (final_outcome && !decision.leased_here) ++carried_outcomes;
  switch (decision.verdict) {
    case OutcomeDecision::Verdict::Ignore:
      ++duplicates;
      return;
    case OutcomeDecision::Verdict::Record: {
      storage::CaseResult result;
      result.case_id = outcome.case_id();
      result.metrics.e_viv = outcome.metrics().e_viv();
      result.metrics.e_drag = outcome.metrics().e_drag();
      result.metrics.p2p.assign(outcome.metrics().p2p().begin(), outcome.metrics().p2p().end());
      result.stats.steps = outcome.stats().steps();
      result.stats.dt_s = outcome.stats().dt();
      result.stats.scheme = printable(outcome.stats().scheme(), kMaxPeerName);
      result.wall_s = outcome.wall_s();
      result.worker = worker_name;
      result_events.push_back(batch.size());
      batch.result(std::move(result));
      return;
    }
    case OutcomeDecision::Verdict::Setback: {
      CaseSetback setback = decision.setback;
      setback.worker_name = worker_name;
      const double t_s = setback.kind == FailureKind::Diverged && std::isfinite(outcome.t_diverged())
                             ? outcome.t_diverged()
                             : std::numeric_limits<double>::quiet_NaN();
      add_setback(setback, why, t_s);
      return;
    }
  }
}

}  // namespace vivfarm::coordinator
