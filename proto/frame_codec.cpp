#include "proto/frame_codec.hpp"

#include "proto/protocol.hpp"

namespace vivfarm::proto {

const char* to_string(FrameFault fault) {
  switch (fault) {
    case FrameFault::Malformed:
      return "malformed";
    case FrameFault::Oversized:
      return "oversized";
    case FrameFault::WrongVersion:
      return "wrong_version";
  }
  return "unknown";
}

DecodedFrame decode_frame(std::string_view bytes, std::size_t max_bytes) {
  DecodedFrame out;
  if (bytes.size() > max_bytes) {
    out.rejection = FrameRejection{FrameFault::Oversized,
                                   "frame of " + std::to_string(bytes.size()) +
                                       " bytes exceeds the limit of " + std::to_string(max_bytes),
                                   0};
    return out;
  }
  if (bytes.empty()) {
    out.rejection = FrameRejection{FrameFault::Malformed, "empty frame", 0};
    return out;
  }
  // ParseFromArray fails on truncated or ill-formed wire data; it does not
  // require fields to be present (proto3), so the body check follows.
  if (!out.envelope.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    out.rejection = FrameRejection{FrameFault::Malformed,
                                   "frame of " + std::to_string(bytes.size()) +
                                       " bytes is not a vivfarm Envelope (garbage or truncated)",
                                   0};
    return out;
  }
  const std::uint32_t version = out.envelope.protocol_version();
  if (version != kProtocolVersion) {
    out.rejection =
        FrameRejection{FrameFault::WrongVersion,
                       "protocol version " + std::to_string(version) +
                           " is not supported; this side speaks version " + std::to_string(kProtocolVersion),
                       version};
    return out;
  }
  if (out.envelope.body_case() == wire::Envelope::BODY_NOT_SET) {
    out.rejection = FrameRejection{FrameFault::Malformed, "envelope without a body", 0};
    return out;
  }
  return out;
}

std::string encode_frame(wire::Envelope& envelope) {
  envelope.set_protocol_version(kProtocolVersion);
  return envelope.SerializeAsString();
}

wire::Envelope make_envelope() {
  wire::Envelope envelope;
  envelope.set_protocol_version(kProtocolVersion);
  return envelope;
}

std::string body_name(const wire::Envelope& envelope) {
  if (envelope.body_case() == wire::Envelope::BODY_NOT_SET) return "none";
  const auto* field = wire::Envelope::descriptor()->FindFieldByNumber(static_cast<int>(envelope.body_case()));
  return field != nullptr ? field->name() : "unknown";
}

}  // namespace vivfarm::proto
