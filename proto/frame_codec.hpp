// Turning one ZeroMQ payload frame into an Envelope and back. Decoding never
// throws and never trusts the peer: a frame is accepted only if it fits the
// size cap, parses completely, speaks kProtocolVersion and carries a body.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "proto/protocol.hpp"
#include "proto/vivfarm.pb.h"

namespace vivfarm::proto {

enum class FrameFault {
  Malformed,     // not an Envelope (garbage, truncated, empty body, bad framing)
  Oversized,     // larger than the cap (kMaxFrameBytes, or the caller's)
  WrongVersion,  // a protocol_version other than kProtocolVersion
};

const char* to_string(FrameFault fault);

struct FrameRejection {
  FrameFault fault = FrameFault::Malformed;
  std::string message;        // why, ready to log
  std::uint32_t version = 0;  // the peer's version, when WrongVersion
};

// Either a usable envelope or the reason it was refused.
struct DecodedFrame {
  wire::Envelope envelope;
  std::optional<FrameRejection> rejection;
  bool ok() const { return !rejection.has_value(); }
};

// `max_bytes`: the largest frame accepted (the coordinator takes kMaxPeerFrameBytes).
DecodedFrame decode_frame(std::string_view bytes, std::size_t max_bytes = kMaxFrameBytes);

// An envelope stamped with kProtocolVersion and serialised.
std::string encode_frame(wire::Envelope& envelope);

// A fresh envelope with the version set; fill its body, then encode_frame.
wire::Envelope make_envelope();

// Name of the envelope's body ("ready", "outcome", ...) for logs.
std::string body_name(const wire::Envelope& envelope);

}  // namespace vivfarm::proto
