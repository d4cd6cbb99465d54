#include "coordinator/status_client.hpp"

#include <zmq.hpp>

#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"

namespace vivfarm::coordinator {

Expected<wire::StatusReply> request_live_status(const std::string& endpoint,
                                                std::chrono::milliseconds timeout,
                                                const proto::CurveClientKeys& keys) {
  try {
    zmq::context_t context(1);
    zmq::socket_t socket(context, zmq::socket_type::dealer);
    socket.set(zmq::sockopt::linger, 0);
    socket.set(zmq::sockopt::maxmsgsize, proto::kTransportMaxMessageBytes);
    if (proto::is_ipv6_endpoint(endpoint)) socket.set(zmq::sockopt::ipv6, true);
    if (!proto::apply_curve_client(socket.handle(), keys)) throw zmq::error_t();
    socket.connect(endpoint);
    wire::Envelope request = proto::make_envelope();
    request.mutable_status_request();
    const std::string payload = proto::encode_frame(request);
    socket.send(zmq::buffer(payload), zmq::send_flags::none);
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (;;) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      zmq::pollitem_t item{socket.handle(), 0, ZMQ_POLLIN, 0};
      zmq::poll(&item, 1, left);
      if ((item.revents & ZMQ_POLLIN) == 0) continue;
      zmq::message_t frame;
      if (!socket.recv(frame, zmq::recv_flags::dontwait)) continue;
      const proto::DecodedFrame decoded =
          proto::decode_frame(std::string_view(static_cast<const char*>(frame.data()), frame.size()));
      if (!decoded.ok()) {
        return Error{"coordinator at " + endpoint + ": unusable reply: " + decoded.rejection->message};
      }
      if (decoded.envelope.has_status_reply()) return decoded.envelope.status_reply();
      if (decoded.envelope.has_refusal()) {
        return Error{"coordinator at " + endpoint +
                     " refused the request: " + decoded.envelope.refusal().message()};
      }
      // Anything else (a heartbeat) is not the answer; keep waiting.
    }
    return Error{
        "no coordinator answered at " + endpoint + " within " + std::to_string(timeout.count()) + " ms" +
        (keys.enabled() ? " (over CURVE: is this its public key, and is this side's key authorized?)"
                        : " (a coordinator with keys answers only a client with --server-key and --key)")};
  } catch (const zmq::error_t& e) {
    return Error{"status request to " + endpoint + ": " + e.what()};
  }
}

}  // namespace vivfarm::coordinator
