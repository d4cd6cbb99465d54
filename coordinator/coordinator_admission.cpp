// Who may connect to the coordinator: with CURVE on, libzmq asks the ZAP handler here (RFC 27,
// inproc://zeromq.zap.01, in the coordinator's own thread) about every handshake, and only a
// client whose public key is in the authorized-keys file is let in. A refused handshake never
// reaches the ROUTER: the peer cannot send a frame, and gets none.
#include <spdlog/spdlog.h>

#include <cctype>

#include "coordinator/internal/coordinator_impl.hpp"

namespace vivfarm::coordinator {

namespace {
constexpr const char* kZapEndpoint = "inproc://zeromq.zap.01";
constexpr const char* kZapDomain = "vivfarm";
}  // namespace

bool loopback_endpoint(const std::string& endpoint) {
  if (endpoint.rfind("ipc://", 0) == 0 || endpoint.rfind("inproc://", 0) == 0) return true;
  if (endpoint.rfind("tcp://", 0) != 0) return false;
  const std::size_t colon = endpoint.rfind(':');
  if (colon == std::string::npos || colon < 6) return false;
  std::string host = endpoint.substr(6, colon - 6);
  // A source address (tcp://SRC;HOST:PORT) is a connect's, not a bind's.
  if (host.find(';') != std::string::npos) return false;
  if (host == "[::1]" || host == "localhost" || host == "lo") return true;
  if (host.rfind("127.", 0) != 0) return false;
  // 127.a.b.c with three more numbers: all of 127.0.0.0/8 is loopback.
  int dots = 0;
  for (char c : host.substr(4)) {
    if (c == '.') {
      ++dots;
    } else if (!std::isdigit(static_cast<unsigned char>(c))) {
      return false;
    }
  }
  return dots == 2;
}

Status Coordinator::Impl::set_up_curve() {
  if (config.curve_secret_key.empty()) return ok_status();
  if (!proto::curve_available()) return Error{"coordinator: this libzmq was built without CURVE (libsodium)"};
  if (proto::curve_key_bytes(config.curve_secret_key).empty())
    return Error{"coordinator: its secret key is not a CURVE key (40 characters of Z85)"};
  for (const proto::AuthorizedKey& key : config.authorized_keys) {
    const std::string bytes = proto::curve_key_bytes(key.public_key);
    if (bytes.empty()) return Error{"coordinator: an authorized key is not a CURVE key: " + key.public_key};
    authorized[bytes] = key.name;
  }
  zap = zmq::socket_t(context, zmq::socket_type::rep);
  zap.set(zmq::sockopt::linger, 0);
  zap.bind(kZapEndpoint);
  router.set(zmq::sockopt::curve_server, true);
  router.set(zmq::sockopt::curve_secretkey, config.curve_secret_key);
  router.set(zmq::sockopt::zap_domain, kZapDomain);
  return ok_status();
}

void Coordinator::Impl::answer_zap() {
  std::vector<zmq::message_t> frames;
  for (;;) {
    frames.clear();
    if (!zmq::recv_multipart(zap, std::back_inserter(frames), zmq::recv_flags::dontwait)) return;
    // version, request id, domain, address, routing id, mechanism, credentials...
    if (frames.size() < 6) continue;  // libzmq never sends this; REP needs no answer to drop it
    const std::string request_id = frames[1].to_string();
    const std::string address = frames[3].to_string();
    const std::string mechanism = frames[5].to_string();
    const std::string key = frames.size() > 6 ? frames[6].to_string() : std::string();
    auto found = mechanism == "CURVE" ? authorized.find(key) : authorized.end();
    const bool admitted = found != authorized.end();
    const std::string key_text = proto::curve_key_text(key);
    if (!admitted) {
      ++rejected.refused_keys;
      if (auto left_out = refusal_log.admit("key")) {
        spdlog::warn("coordinator: refused a connection from {}: {} ({} refused so far){}",
                     printable(address),
                     mechanism != "CURVE" ? "mechanism " + printable(mechanism)
                                          : "key " + key_text + " is not in the authorized-keys file",
                     rejected.refused_keys, RefusalLog::note(*left_out));
      }
    }
    const std::string reply[] = {"1.0",
                                 request_id,
                                 admitted ? "200" : "400",
                                 admitted ? "OK" : "key not authorized",
                                 admitted ? key_text : "",
                                 ""};
    for (std::size_t i = 0; i < std::size(reply); ++i) {
      zap.send(zmq::buffer(reply[i]),
               i + 1 < std::size(reply) ? zmq::send_flags::sndmore : zmq::send_flags::none);
    }
  }
}

}  // namespace vivfarm::coordinator
