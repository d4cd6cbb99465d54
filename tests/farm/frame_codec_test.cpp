// Decoding a peer's frame: what is accepted, what is refused and why.
#include <gtest/gtest.h>

#include "proto/content_hash.hpp"
#include "proto/frame_codec.hpp"
#include "proto/protocol.hpp"

namespace vivfarm::proto {
namespace {

std::string ready_frame() {
  wire::Envelope e = make_envelope();
  e.mutable_ready()->set_worker_name("host:1");
  e.mutable_ready()->set_jobs(4);
  e.mutable_ready()->set_credit(5);
  return encode_frame(e);
}

TEST(FrameCodec, RoundTripKeepsTheBodyAndTheVersion) {
  const DecodedFrame d = decode_frame(ready_frame());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.envelope.protocol_version(), kProtocolVersion);
  ASSERT_TRUE(d.envelope.has_ready());
  EXPECT_EQ(d.envelope.ready().worker_name(), "host:1");
  EXPECT_EQ(d.envelope.ready().credit(), 5u);
  EXPECT_EQ(body_name(d.envelope), "ready");
}

TEST(FrameCodec, EveryTruncationOfAFrameIsRefused) {
  const std::string frame = ready_frame();
  // The body is one length-delimited field: any cut inside it breaks its
  // declared length, and a cut before it leaves an envelope without a body.
  for (std::size_t n = 0; n < frame.size(); ++n) {
    const DecodedFrame d = decode_frame(std::string_view(frame).substr(0, n));
    ASSERT_FALSE(d.ok()) << "cut at " << n << " of " << frame.size();
    EXPECT_EQ(d.rejection->fault, FrameFault::Malformed);
  }
}

TEST(FrameCodec, GarbageOversizedAndOtherVersionsAreRefusedByKind) {
  EXPECT_EQ(decode_frame("\xff\xff\xff\xff garbage").rejection->fault, FrameFault::Malformed);
  EXPECT_EQ(decode_frame("").rejection->fault, FrameFault::Malformed);
  const std::string big(kMaxFrameBytes + 1, '\0');
  EXPECT_EQ(decode_frame(big).rejection->fault, FrameFault::Oversized);

  wire::Envelope future;
  future.set_protocol_version(kProtocolVersion + 1);
  future.mutable_heartbeat();
  const DecodedFrame d = decode_frame(future.SerializeAsString());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.rejection->fault, FrameFault::WrongVersion);
  EXPECT_EQ(d.rejection->version, kProtocolVersion + 1);
  EXPECT_NE(d.rejection->message.find("version " + std::to_string(kProtocolVersion + 1)), std::string::npos);
}

TEST(FrameCodec, AFrameOfExactlyTheLimitIsNotOversized) {
  wire::Envelope e = make_envelope();
  e.mutable_text_reply()->set_hash("h");
  e.mutable_text_reply()->set_found(true);
  // Pad the text so the whole frame is exactly kMaxFrameBytes (a few bytes
  // of field tags and lengths around it).
  std::string text(kMaxFrameBytes - 16, 'a');
  e.mutable_text_reply()->set_text(text);
  std::string frame = encode_frame(e);
  const std::size_t over = frame.size() - kMaxFrameBytes;
  text.resize(text.size() - over);
  e.mutable_text_reply()->set_text(text);
  frame = encode_frame(e);
  ASSERT_EQ(frame.size(), kMaxFrameBytes);
  EXPECT_TRUE(decode_frame(frame).ok());
}

TEST(FrameCodec, TheCallersCapRefusesWhatTheDefaultWouldTake) {
  wire::Envelope e = make_envelope();
  e.mutable_ready()->set_worker_name(std::string(kMaxPeerFrameBytes, 'n'));
  const std::string frame = encode_frame(e);
  EXPECT_TRUE(decode_frame(frame).ok());
  const DecodedFrame d = decode_frame(frame, kMaxPeerFrameBytes);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.rejection->fault, FrameFault::Oversized);
}

TEST(ContentHash, NamesTheBytesAndTheirLength) {
  // FNV-1a 64 of "a": 0xaf63dc4c8601ec8c (the published test vector).
  EXPECT_EQ(content_hash("a"), "fnv1a64-af63dc4c8601ec8c-1");
  EXPECT_EQ(content_hash(""), "");
  EXPECT_NE(content_hash("deck 1"), content_hash("deck 2"));
}

}  // namespace
}  // namespace vivfarm::proto
