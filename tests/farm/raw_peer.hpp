// A peer of the coordinator written by hand, for the tests of what a coordinator takes from a
// peer: a DEALER that sends any envelope (or bytes) and reads replies, with no worker logic.
#pragma once

#include <gtest/gtest.h>

#include <chrono>
#include <optional>
#include <string>

#include <zmq.hpp>

#include "proto/curve_keys.hpp"
#include "proto/frame_codec.hpp"

namespace vivfarm::farm_test {

class RawPeer {
 public:
  RawPeer(zmq::context_t& context, const std::string& endpoint, const proto::CurveClientKeys& keys = {})
      : socket_(context, zmq::socket_type::dealer) {
    socket_.set(zmq::sockopt::linger, 0);
    proto::apply_curve_client(socket_.handle(), keys);
    socket_.connect(endpoint);
  }

  void send(wire::Envelope envelope) {
    const std::string payload = proto::encode_frame(envelope);
    socket_.send(zmq::buffer(payload), zmq::send_flags::dontwait);
  }
  void send_bytes(const std::string& bytes) { socket_.send(zmq::buffer(bytes), zmq::send_flags::dontwait); }

  void ready(const std::string& name, std::uint32_t credit, std::uint32_t jobs = 1,
             std::uint64_t instance = 0) {
    wire::Envelope e = proto::make_envelope();
    e.mutable_ready()->set_worker_name(name);
    e.mutable_ready()->set_jobs(jobs);
    e.mutable_ready()->set_credit(credit);
    e.mutable_ready()->set_instance(instance);
    send(e);
  }
  void heartbeat() {
    wire::Envelope e = proto::make_envelope();
    e.mutable_heartbeat();
    send(e);
  }
  void started(const std::string& study_key, std::int64_t case_id, std::uint32_t attempt) {
    wire::Envelope e = proto::make_envelope();
    e.mutable_started()->set_study_key(study_key);
    e.mutable_started()->set_case_id(case_id);
    e.mutable_started()->set_attempt(attempt);
    send(e);
  }

  // The next envelope within `bound` whose body is `body` (others are skipped); nullopt if none.
  std::optional<wire::Envelope> next(wire::Envelope::BodyCase body, std::chrono::milliseconds bound) {
    const auto deadline = std::chrono::steady_clock::now() + bound;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) return std::nullopt;
      zmq::pollitem_t item{socket_.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, left);
      zmq::message_t frame;
      while (socket_.recv(frame, zmq::recv_flags::dontwait)) {
        wire::Envelope e;
        if (e.ParseFromArray(frame.data(), static_cast<int>(frame.size())) && e.body_case() == body) return e;
      }
    }
  }

 private:
  zmq::socket_t socket_;
};

// An OK outcome with plausible metrics (3 sensors) for `case_id`, lease `attempt`.
inline wire::Envelope ok_outcome(const std::string& study_key, std::int64_t case_id, std::uint32_t attempt,
                                 double e_viv = 1.0, double p2p = 0.1, int sensors = 3) {
  wire::Envelope e = proto::make_envelope();
  wire::CaseOutcome* o = e.mutable_outcome();
  o->set_study_key(study_key);
  o->set_case_id(case_id);
  o->set_attempt(attempt);
  o->set_kind(wire::OUTCOME_OK);
  o->mutable_metrics()->set_e_viv(e_viv);
  o->mutable_metrics()->set_e_drag(2.0);
  for (int k = 0; k < sensors; ++k) o->mutable_metrics()->add_p2p(p2p);
  o->mutable_stats()->set_dt(1e-4);
  o->mutable_stats()->set_scheme("auto");
  o->set_credit(1);
  return e;
}

}  // namespace vivfarm::farm_test
